// The measured states as CSV: read_rheology_csv and its inverse, rheology_csv (rheology_fit.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "core/error.hpp"
#include "models/rheology_fit_internal.hpp"

namespace segflow {

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(trim(cur));
  return out;
}

const std::map<std::string, double RheologyPoint::*>& csv_columns() {
  static const std::map<std::string, double RheologyPoint::*> m = {
      {"I", &RheologyPoint::I},          {"I_err", &RheologyPoint::I_err},
      {"phi", &RheologyPoint::phi},      {"phi_err", &RheologyPoint::phi_err},
      {"z", &RheologyPoint::z},          {"z_err", &RheologyPoint::z_err},
      {"T_bar", &RheologyPoint::T_bar},  {"T_bar_err", &RheologyPoint::T_bar_err},
      {"w_s", &RheologyPoint::w_s},      {"w_s_err", &RheologyPoint::w_s_err},
      {"d", &RheologyPoint::d},          {"rho_ratio", &RheologyPoint::rho_ratio},
      {"g_n", &RheologyPoint::g_n},      {"w_size", &RheologyPoint::w_size},
      {"w_size_err", &RheologyPoint::w_size_err}, {"size_ratio", &RheologyPoint::size_ratio}};
  return m;
}

}  // namespace

RheologyData read_rheology_csv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot open the CSV file");
  RheologyData data;
  std::string line;
  int lineno = 0;
  std::vector<double RheologyPoint::*> target;  // per column; nullptr = ignored
  std::vector<std::string> header;
  int source_col = -1;
  bool have_header = false;
  while (std::getline(f, line)) {
    ++lineno;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> cells = split_csv(t);
    const std::string where = path + ":" + std::to_string(lineno);
    if (!have_header) {
      have_header = true;
      header = cells;
      std::vector<std::string> ignored;
      for (const auto& h : cells) {
        if (h.empty()) throw InputError(where + ": empty column name in the header");
        if (std::count(cells.begin(), cells.end(), h) > 1)
          throw InputError(where + ": column '" + h + "' appears twice in the header");
        auto it = csv_columns().find(h);
        target.push_back(it == csv_columns().end() ? nullptr : it->second);
        if (h == "source") source_col = static_cast<int>(target.size()) - 1;  // text: where the point came from
        else if (it == csv_columns().end()) ignored.push_back(h);
      }
      if (std::find(cells.begin(), cells.end(), "I") == cells.end())
        throw InputError(where + ": the header has no column 'I' (expected a header row naming the columns, e.g. "
                                 "I,phi,phi_err,z,z_err,T_bar,T_bar_err,w_s,w_s_err,d,rho_ratio)");
      for (const auto& h : cells)
        if (h.size() > 4 && h.substr(h.size() - 4) == "_err" && csv_columns().count(h) &&
            std::find(cells.begin(), cells.end(), h.substr(0, h.size() - 4)) == cells.end())
          throw InputError(where + ": column '" + h + "' without its value column '" + h.substr(0, h.size() - 4) + "'");
      if (!ignored.empty()) {
        std::string s;
        for (const auto& h : ignored) s += (s.empty() ? "" : ", ") + h;
        data.warnings.push_back(path + ": ignored columns: " + s);
      }
      continue;
    }
    if (cells.size() != header.size())
      throw InputError(where + ": " + std::to_string(cells.size()) + " fields, expected " +
                       std::to_string(header.size()) + " (one per header column)");
    RheologyPoint p;
    p.source = where;
    for (std::size_t k = 0; k < cells.size(); ++k) {
      if (static_cast<int>(k) == source_col) p.source = where + " (" + cells[k] + ")";
      if (!target[k]) continue;
      const std::string& s = cells[k];
      if (s.empty() || s == "nan" || s == "NaN") continue;
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(s, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != s.size() || !std::isfinite(v))
        throw InputError(where + ": column '" + header[k] + "': '" + s + "' is not a finite number");
      p.*target[k] = v;
    }
    if (!std::isfinite(p.I)) throw InputError(where + ": column 'I' is empty: every row needs an inertia number");
    data.points.push_back(p);
  }
  if (!have_header) throw InputError(path + ": empty file (expected a header row naming the columns, then data rows)");
  if (data.points.empty()) throw InputError(path + ": a header but no data rows");
  return data;
}

std::string rheology_csv(const RheologyData& data, const std::vector<std::string>& header) {
  std::vector<std::string> cols;
  for (const auto& [name, member] : csv_columns())
    for (const auto& p : data.points)
      if (std::isfinite(p.*member)) {
        cols.push_back(name);
        break;
      }
  std::string s;
  for (const auto& h : header) s += "# " + h + "\n";
  for (std::size_t k = 0; k < cols.size(); ++k) {
    if (k) s += ",";  // appended, not const char* + string: GCC 12 -Wrestrict false positive
    s += cols[k];
  }
  s += ",source\n";
  for (const auto& p : data.points) {
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const double v = p.*csv_columns().at(cols[k]);
      char b[40];
      std::snprintf(b, sizeof b, "%.17g", v);
      if (k) s += ",";
      s += std::isfinite(v) ? std::string(b) : std::string("nan");
    }
    s += "," + p.source + "\n";
  }
  return s;
}

}  // namespace segflow
