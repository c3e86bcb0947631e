#include "io/readable_json.hpp"

#include <algorithm>
#include <sstream>
#include <utility>
#include <vector>

namespace segflow {

namespace {

// Longest suffixes first, so `_m2_per_s` wins over `_s`.
const std::vector<std::pair<std::string, std::string>>& unit_suffixes() {
  static const std::vector<std::pair<std::string, std::string>> u = {
      {"_m2_per_s", "m^2/s"}, {"_rad_per_s", "rad/s"}, {"_m_per_s", "m/s"}, {"_1_per_s", "1/s"},
      {"_kg_per_m3", "kg/m^3"}, {"_Pa", "Pa"}, {"_Hz", "Hz"}, {"_deg", "deg"}, {"_rad", "rad"},
      {"_m", "m"}, {"_s", "s"}};
  return u;
}

std::pair<std::string, std::string> name_and_unit(const std::string& key) {
  for (const auto& [suffix, unit] : unit_suffixes())
    if (key.size() > suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0)
      return {key.substr(0, key.size() - suffix.size()), unit};
  return {key, ""};
}

std::string value_text(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) {
    std::ostringstream os;
    os << v.get<double>();
    return os.str();
  }
  if (v.is_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + value_text(v[i]);
    return s + "]";
  }
  return v.dump();
}

}  // namespace

std::string readable_json(const nlohmann::json& object, const std::string& indent) {
  if (!object.is_object()) return indent + value_text(object) + "\n";
  std::size_t width = 0;
  for (const auto& [k, v] : object.items()) width = std::max(width, name_and_unit(k).first.size());
  std::ostringstream os;
  for (const auto& [k, v] : object.items()) {
    const auto [name, unit] = name_and_unit(k);
    if (v.is_object()) {
      os << indent << name << ":\n" << readable_json(v, indent + "  ");
      continue;
    }
    os << indent << name << std::string(width - name.size(), ' ') << " = " << value_text(v)
       << (unit.empty() ? "" : " " + unit) << "\n";
  }
  return os.str();
}

}  // namespace segflow
