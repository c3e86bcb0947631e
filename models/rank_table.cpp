#include "models/rank_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/error.hpp"

namespace segflow {

namespace {

// Each column: its name and where its value goes in a RankPoint.
struct Column {
  std::string name;
  bool required;
  std::function<double&(RankPoint&)> real;          // numeric columns
  std::function<std::string&(RankPoint&)> text;     // text columns
};

const std::vector<Column>& columns() {
  static const std::vector<Column> cols = {
      {"IS", true, [](RankPoint& p) -> double& { return p.IS; }, nullptr},
      {"drum_diameter_m", true, [](RankPoint& p) -> double& { return p.drum_diameter; }, nullptr},
      {"rpm", true, [](RankPoint& p) -> double& { return p.rpm; }, nullptr},
      {"fill", true, [](RankPoint& p) -> double& { return p.fill; }, nullptr},
      {"rho1_kg_m3", true, [](RankPoint& p) -> double& { return p.rho1; }, nullptr},
      {"rho2_kg_m3", true, [](RankPoint& p) -> double& { return p.rho2; }, nullptr},
      {"d1_m", true, [](RankPoint& p) -> double& { return p.d1; }, nullptr},
      {"d2_m", true, [](RankPoint& p) -> double& { return p.d2; }, nullptr},
      {"theta_deg", true, [](RankPoint& p) -> double& { return p.theta_deg; }, nullptr},
      {"label", false, nullptr, [](RankPoint& p) -> std::string& { return p.label; }},
      {"IS_se", false, [](RankPoint& p) -> double& { return p.IS_se; }, nullptr},
      {"c1", false, [](RankPoint& p) -> double& { return p.c1; }, nullptr},
      {"theta_s_deg", false, [](RankPoint& p) -> double& { return p.theta_s_deg; }, nullptr},
      {"shear_rate_1_s", false, [](RankPoint& p) -> double& { return p.shear_rate; }, nullptr},
      {"packing", false, [](RankPoint& p) -> double& { return p.packing; }, nullptr},
      {"run_closure", false, nullptr, [](RankPoint& p) -> std::string& { return p.run_closure; }},
      {"run_f_over_f_crit", false, [](RankPoint& p) -> double& { return p.run_f_ratio; }, nullptr},
  };
  return cols;
}

std::string all_names() {
  std::string s;
  for (const auto& c : columns()) s += (s.empty() ? "" : ", ") + c.name + (c.required ? " (required)" : "");
  return s + "; columns named ratio.* are derived output and ignored";
}

struct Field {
  std::string text;
  int column = 0;  // 1-based character column of the field's start
};

// Splits one CSV line; fields may be double-quoted ("" is a quote inside).
std::vector<Field> split(const std::string& line, const SourcePos& where) {
  std::vector<Field> out;
  std::size_t i = 0;
  while (true) {
    Field f;
    f.column = static_cast<int>(i) + 1;
    if (i < line.size() && line[i] == '"') {
      ++i;
      while (true) {
        if (i >= line.size()) throw InputError({where.file, where.line, f.column}, "", "unterminated quoted field");
        if (line[i] == '"' && i + 1 < line.size() && line[i + 1] == '"') {
          f.text += '"';
          i += 2;
        } else if (line[i] == '"') {
          ++i;
          break;
        } else {
          f.text += line[i++];
        }
      }
      if (i < line.size() && line[i] != ',')
        throw InputError({where.file, where.line, static_cast<int>(i) + 1}, "", "expected ',' after a quoted field");
    } else {
      while (i < line.size() && line[i] != ',') f.text += line[i++];
      while (!f.text.empty() && (f.text.back() == ' ' || f.text.back() == '\r')) f.text.pop_back();
      while (!f.text.empty() && f.text.front() == ' ') f.text.erase(0, 1);
    }
    out.push_back(f);
    if (i >= line.size()) return out;
    ++i;  // the comma
  }
}

double parse_real(const Field& f, const SourcePos& at, const std::string& key) {
  double v = 0.0;
  const char* b = f.text.data();
  const char* e = b + f.text.size();
  const auto r = std::from_chars(b, e, v);
  if (r.ec != std::errc() || r.ptr != e || !std::isfinite(v))
    throw InputError(at, key, "'" + f.text + "' is not a finite number");
  return v;
}

}  // namespace

const std::vector<std::string>& rank_table_required_columns() {
  static const std::vector<std::string> v = [] {
    std::vector<std::string> out;
    for (const auto& c : columns())
      if (c.required) out.push_back(c.name);
    return out;
  }();
  return v;
}

const std::vector<std::string>& rank_table_optional_columns() {
  static const std::vector<std::string> v = [] {
    std::vector<std::string> out;
    for (const auto& c : columns())
      if (!c.required) out.push_back(c.name);
    return out;
  }();
  return v;
}

std::vector<RankPoint> parse_rank_table(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  std::vector<const Column*> map;  // per field of the header: its column, or null (ignored)
  std::vector<RankPoint> out;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    const SourcePos here{file, lineno, 1};
    const std::vector<Field> fields = split(line, here);
    if (map.empty()) {
      for (const Field& f : fields) {
        const Column* col = nullptr;
        for (const auto& c : columns())
          if (c.name == f.text) col = &c;
        if (!col && f.text.rfind("ratio.", 0) != 0)
          throw InputError({file, lineno, f.column}, f.text, "unknown column; allowed: " + all_names());
        for (const Column* prev : map)
          if (col && prev == col) throw InputError({file, lineno, f.column}, f.text, "column given twice");
        map.push_back(col);
      }
      for (const auto& c : columns())
        if (c.required && std::find(map.begin(), map.end(), &c) == map.end())
          throw InputError({file, lineno, 1}, c.name, "required column missing from the header; allowed: " + all_names());
      continue;
    }
    if (fields.size() != map.size())
      throw InputError(here, "", std::to_string(fields.size()) + " fields, but the header has " + std::to_string(map.size()));
    RankPoint p;
    p.source = file + ":" + std::to_string(lineno);
    p.where = {file, lineno, 1};
    for (std::size_t k = 0; k < fields.size(); ++k)
      if (map[k]) p.column[map[k]->name] = fields[k].column;
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const Column* c = map[k];
      if (!c) continue;
      const SourcePos at{file, lineno, fields[k].column};
      if (c->text) {
        c->text(p) = fields[k].text;
      } else if (fields[k].text.empty()) {
        if (c->required) throw InputError(at, c->name, "empty; a number is required");
      } else {
        c->real(p) = parse_real(fields[k], at, c->name);
      }
    }
    rank_flow(p);  // every range and consistency check, naming file:line:column
    if (p.label.empty()) p.label = "line " + std::to_string(lineno);
    out.push_back(std::move(p));
  }
  if (map.empty()) throw InputError(SourcePos{file, 1, 1}, "", "no header line; expected columns: " + all_names());
  return out;
}

std::vector<RankPoint> read_rank_table(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError("cannot read '" + path + "'");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_rank_table(ss.str(), path);
}

std::string exact_number(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

namespace {
std::string quoted(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}
}  // namespace

std::string write_rank_table(const std::vector<RankPoint>& points, const DerivedColumns& derived) {
  std::ostringstream os;
  bool first = true;
  for (const auto& c : columns()) os << (first ? "" : ",") << c.name, first = false;
  for (const auto& [name, _] : derived) os << "," << name;
  os << "\n";
  for (std::size_t i = 0; i < points.size(); ++i) {
    RankPoint p = points[i];
    first = true;
    for (const auto& c : columns()) {
      os << (first ? "" : ",") << (c.text ? quoted(c.text(p)) : exact_number(c.real(p)));
      first = false;
    }
    for (const auto& [_, values] : derived) os << "," << exact_number(values.at(i));
    os << "\n";
  }
  return os.str();
}

}  // namespace segflow
