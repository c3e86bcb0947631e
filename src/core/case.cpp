#include "core/case.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "core/toml_depth.hpp"

namespace segflow {

const char* to_string(KeyType t) {
  switch (t) {
    case KeyType::Real: return "real";
    case KeyType::Int: return "integer";
    case KeyType::String: return "string";
    case KeyType::Bool: return "boolean";
  }
  return "?";
}

namespace {

std::string fmt_num(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string value_str(const KeyValue& v) {
  if (auto d = std::get_if<double>(&v)) return fmt_num(*d);
  if (auto i = std::get_if<long>(&v)) return std::to_string(*i);
  if (auto s = std::get_if<std::string>(&v)) return "\"" + *s + "\"";
  return std::get<bool>(v) ? "true" : "false";
}

std::string parent_of(const std::string& path) {
  auto p = path.rfind('.');
  return p == std::string::npos ? "" : path.substr(0, p);
}

SourcePos pos_of(const toml::source_region& r, const std::string& file) {
  return SourcePos{file, static_cast<int>(r.begin.line), static_cast<int>(r.begin.column)};
}

// Flattens a TOML table into dotted keys; arrays are not part of the case language.
void flatten(const toml::table& t, const std::string& prefix, const std::string& file,
             std::map<std::string, RawCase::Entry>& out, std::vector<std::string>& tables,
             std::map<std::string, SourcePos>& table_pos) {
  for (auto&& [k, node] : t) {
    const std::string path = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const SourcePos where = pos_of(k.source(), file);
    if (auto sub = node.as_table()) {
      tables.push_back(path);
      table_pos[path] = where;
      flatten(*sub, path, file, out, tables, table_pos);
    } else if (auto d = node.as_floating_point()) {
      out[path] = {d->get(), KeyType::Real, where};
    } else if (auto i = node.as_integer()) {
      out[path] = {static_cast<long>(i->get()), KeyType::Int, where};
    } else if (auto s = node.as_string()) {
      out[path] = {s->get(), KeyType::String, where};
    } else if (auto b = node.as_boolean()) {
      out[path] = {b->get(), KeyType::Bool, where};
    } else {
      throw InputError(where, path, "arrays, dates and inline arrays are not used in segflow cases");
    }
  }
}

}  // namespace

std::string KeySpec::expectation() const {
  switch (type) {
    case KeyType::String:
      return allowed.empty() ? "a string" : "one of: " + join(allowed);
    case KeyType::Bool:
      return "true or false";
    case KeyType::Int:
    case KeyType::Real: {
      const bool lo_open = min_exclusive || std::isinf(min);
      std::string r = std::string(lo_open ? "(" : "[") + fmt_num(min) + ", " + fmt_num(max) +
                      (std::isinf(max) ? ")" : "]");
      return std::string(type == KeyType::Int ? "an integer" : "a number") + " in " + r +
             (unit.empty() || unit == "-" ? "" : " " + unit);
    }
  }
  return "";
}

KeySpec real_key(std::string path, std::string unit, std::optional<double> def, double min,
                 double max, std::string doc, bool min_exclusive) {
  KeySpec k;
  k.path = std::move(path);
  k.type = KeyType::Real;
  k.unit = std::move(unit);
  if (def) k.default_value = *def;
  k.min = min;
  k.max = max;
  k.min_exclusive = min_exclusive;
  k.doc = std::move(doc);
  return k;
}

KeySpec int_key(std::string path, std::optional<long> def, long min, long max, std::string doc) {
  KeySpec k;
  k.path = std::move(path);
  k.type = KeyType::Int;
  k.unit = "-";
  if (def) k.default_value = *def;
  k.min = static_cast<double>(min);
  k.max = static_cast<double>(max);
  k.doc = std::move(doc);
  return k;
}

KeySpec string_key(std::string path, std::optional<std::string> def,
                   std::vector<std::string> allowed, std::string doc) {
  KeySpec k;
  k.path = std::move(path);
  k.type = KeyType::String;
  if (def) k.default_value = *def;
  k.allowed = std::move(allowed);
  k.doc = std::move(doc);
  return k;
}

KeySpec bool_key(std::string path, bool def, std::string doc) {
  KeySpec k;
  k.path = std::move(path);
  k.type = KeyType::Bool;
  k.default_value = def;
  k.doc = std::move(doc);
  return k;
}

void Schema::add(KeySpec k) {
  for (auto& existing : keys_)
    if (existing.path == k.path) {
      existing = std::move(k);  // later declarations refine earlier ones
      return;
    }
  keys_.push_back(std::move(k));
}

void Schema::add_table_doc(const std::string& table, std::string doc) { table_docs_[table] = std::move(doc); }

void Schema::add_params(const std::string& table, const std::vector<ParamSpec>& params) {
  for (const auto& p : params)
    add(real_key(table + "." + p.name, p.unit, p.default_value, p.min, p.max, p.doc, p.min_exclusive));
}

const KeySpec* Schema::find(const std::string& path) const {
  for (const auto& k : keys_)
    if (k.path == path) return &k;
  return nullptr;
}

std::vector<std::string> Schema::keys_in(const std::string& table) const {
  std::vector<std::string> out;
  for (const auto& k : keys_)
    if (parent_of(k.path) == table) out.push_back(k.path.substr(table.empty() ? 0 : table.size() + 1));
  return out;
}

std::vector<std::string> Schema::tables() const {
  std::vector<std::string> out;
  for (const auto& k : keys_) {
    std::string t = parent_of(k.path);
    while (!t.empty()) {
      if (std::find(out.begin(), out.end(), t) == out.end()) out.push_back(t);
      t = parent_of(t);
    }
  }
  return out;
}

std::string Schema::reference_markdown() const {
  std::ostringstream os;
  for (const auto& t : tables()) {
    os << "## [" << t << "]\n";
    auto d = table_docs_.find(t);
    if (d != table_docs_.end()) os << d->second << "\n";
    os << "\n| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
    for (const auto& k : keys_) {
      if (parent_of(k.path) != t) continue;
      os << "| `" << k.path << "` | " << to_string(k.type) << " | " << (k.unit.empty() ? "" : k.unit)
         << " | " << (k.default_value ? value_str(*k.default_value) : "(unset)") << " | "
         << k.expectation() << " | " << k.doc << " |\n";
    }
    os << "\n";
  }
  return os.str();
}

Override parse_override(const std::string& text) {
  auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set expects table.key=value, got '" + text + "'");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

RawCase RawCase::from_string(const std::string& text, const std::string& label) {
  RawCase rc;
  rc.file_ = label;
  check_toml_nesting(text, label);  // before toml++, whose recursion a deep header overflows
  try {
    toml::table t = toml::parse(text, label);
    flatten(t, "", label, rc.entries_, rc.tables_, rc.table_pos);
    for (const auto& [path, e] : rc.entries_) rc.from_file_[path] = true;
  } catch (const toml::parse_error& e) {
    throw InputError(pos_of(e.source(), label), "", "TOML syntax error: " + std::string(e.description()));
  }
  return rc;
}

RawCase RawCase::from_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open case file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return from_string(ss.str(), path);
}

void RawCase::apply(const std::vector<Override>& overrides) {
  for (const auto& o : overrides) {
    const SourcePos where{"", 0, 0};
    KeyValue v = o.value;
    KeyType type = KeyType::String;
    try {
      check_toml_nesting("v = " + o.value, "--set " + o.path);
      toml::table t = toml::parse("v = " + o.value);
      const toml::node& n = *t.get("v");
      if (auto d = n.as_floating_point()) { v = d->get(); type = KeyType::Real; }
      else if (auto i = n.as_integer()) { v = static_cast<long>(i->get()); type = KeyType::Int; }
      else if (auto b = n.as_boolean()) { v = b->get(); type = KeyType::Bool; }
      else if (auto s = n.as_string()) { v = s->get(); type = KeyType::String; }
    } catch (const toml::parse_error&) {
      // Bare words such as `savage` are strings on the command line.
    }
    if (!overridden_.count(o.path)) {
      auto old = entries_.find(o.path);
      overridden_[o.path] = old != entries_.end() && from_file_.count(o.path) ? value_str(old->second.value) : "";
    }
    from_file_.erase(o.path);
    entries_[o.path] = {v, type, where};
  }
}

std::vector<std::string> RawCase::drop_keys_of_replaced_models(const Schema& schema) {
  std::vector<std::string> warnings;
  for (const auto& [sel, file_value] : overridden_) {
    const auto dot = sel.rfind('.');
    if (dot == std::string::npos) continue;
    const std::string leaf = sel.substr(dot + 1), table = sel.substr(0, dot);
    const auto now = entries_.find(sel);
    if ((leaf != "model" && leaf != "kind") || now == entries_.end() || value_str(now->second.value) == file_value)
      continue;
    std::string dropped;
    for (auto it = entries_.begin(); it != entries_.end();) {
      const bool under = it->first.compare(0, table.size() + 1, table + ".") == 0;
      if (under && from_file_.count(it->first) && !schema.find(it->first)) {
        dropped += (dropped.empty() ? "" : ", ") + it->first + " (" + it->second.where.str() + ")";
        it = entries_.erase(it);
      } else {
        ++it;
      }
    }
    const auto known = schema.tables();
    std::erase_if(tables_, [&](const std::string& t) {
      const bool under = t.compare(0, table.size() + 1, table + ".") == 0;
      const bool gone = under && std::find(known.begin(), known.end(), t) == known.end() && !schema.find(t);
      if (gone) dropped += (dropped.empty() ? "[" : ", [") + t + "] (" + table_pos[t].str() + ")";
      return gone;
    });
    if (!dropped.empty())
      warnings.push_back("--set " + sel + "=" + value_str(now->second.value) + " replaces the file's " +
                         (file_value.empty() ? "default" : file_value) + "; dropped the keys the new choice does not take: " +
                         dropped);
  }
  return warnings;
}

std::optional<std::string> RawCase::peek_string(const std::string& path) const {
  auto it = entries_.find(path);
  if (it == entries_.end()) return std::nullopt;
  if (auto s = std::get_if<std::string>(&it->second.value)) return *s;
  return std::nullopt;
}

Case Case::resolve(RawCase raw, const Schema& schema) {
  Case c;
  c.warnings_ = raw.drop_keys_of_replaced_models(schema);
  c.file_ = raw.file();
  c.schema_ = schema;
  const auto known_tables = schema.tables();
  for (const auto& t : raw.tables_seen()) {
    if (std::find(known_tables.begin(), known_tables.end(), t) == known_tables.end() && !schema.find(t)) {
      auto parent = parent_of(t);
      std::vector<std::string> siblings;
      for (const auto& k : known_tables)
        if (parent_of(k) == parent) siblings.push_back("[" + k + "]");
      throw InputError(raw.table_pos.at(t), t, "unknown table; allowed tables here: " + join(siblings));
    }
  }
  for (const auto& [path, e] : raw.entries()) {
    const KeySpec* k = schema.find(path);
    if (!k) {
      const auto table = parent_of(path);
      const auto allowed = schema.keys_in(table);
      if (allowed.empty()) {
        std::vector<std::string> tbls;
        for (const auto& t : known_tables)
          if (parent_of(t).empty()) tbls.push_back("[" + t + "]");
        throw InputError(e.where, path, "unknown key; its table '" + table + "' is not part of this case. Tables: " + join(tbls));
      }
      throw InputError(e.where, path, "unknown key; keys allowed in [" + table + "]: " + join(allowed));
    }
    KeyValue v = e.value;
    const std::string got = std::string(to_string(e.type)) + " " + value_str(e.value);
    if (k->type == KeyType::Real && e.type == KeyType::Int) v = static_cast<double>(std::get<long>(e.value));
    else if (k->type != e.type)
      throw InputError(e.where, path, "expected " + k->expectation() + ", got " + got);
    if (k->type == KeyType::Real || k->type == KeyType::Int) {
      const double x = k->type == KeyType::Real ? std::get<double>(v) : static_cast<double>(std::get<long>(v));
      const bool lo_ok = k->min_exclusive ? x > k->min : x >= k->min;
      if (!std::isfinite(x) || !lo_ok || x > k->max)
        throw InputError(e.where, path, "expected " + k->expectation() + ", got " + value_str(v));
    }
    if (k->type == KeyType::String && !k->allowed.empty() &&
        std::find(k->allowed.begin(), k->allowed.end(), std::get<std::string>(v)) == k->allowed.end())
      throw InputError(e.where, path, "expected " + k->expectation() + ", got " + value_str(v));
    c.values_[path] = {v, true, e.where};
  }
  for (const auto& k : schema.keys())
    if (!c.values_.count(k.path) && k.default_value) c.values_[k.path] = {*k.default_value, false, {}};
  return c;
}

const Case::Value& Case::at(const std::string& path, KeyType expected) const {
  const KeySpec* k = schema_.find(path);
  if (!k) throw std::logic_error("case key '" + path + "' is not in the schema");
  if (k->type != expected) throw std::logic_error("case key '" + path + "' read with the wrong type");
  auto it = values_.find(path);
  if (it == values_.end())
    throw InputError(SourcePos{file_, 0, 0}, path, "this key is required here: " + k->expectation() + " (" + k->doc + ")");
  return it->second;
}

double Case::real(const std::string& path) const { return std::get<double>(at(path, KeyType::Real).value); }
long Case::integer(const std::string& path) const { return std::get<long>(at(path, KeyType::Int).value); }
const std::string& Case::str(const std::string& path) const { return std::get<std::string>(at(path, KeyType::String).value); }
bool Case::boolean(const std::string& path) const { return std::get<bool>(at(path, KeyType::Bool).value); }
bool Case::has(const std::string& path) const { return values_.count(path) != 0; }
bool Case::given(const std::string& path) const {
  auto it = values_.find(path);
  return it != values_.end() && it->second.given;
}
SourcePos Case::where(const std::string& path) const {
  auto it = values_.find(path);
  if (it == values_.end() || !it->second.given) return SourcePos{file_, 1, 1};
  return it->second.where;
}

void Case::fail(const std::string& path, const std::string& message) const {
  throw InputError(where(path), path, message);
}

ParamValues Case::params_under(const std::string& table) const {
  ParamValues out;
  for (const auto& [path, v] : values_)
    if (parent_of(path) == table && v.given)
      if (auto d = std::get_if<double>(&v.value)) out.set(path.substr(table.size() + 1), *d, v.where);
  return out;
}

void Case::restate_default(const std::string& path, double used) {
  auto it = values_.find(path);
  if (it == values_.end() || it->second.given || !std::holds_alternative<double>(it->second.value)) return;
  it->second.value = used;
}

std::string Case::to_toml() const {
  toml::table root;
  for (const auto& [path, v] : values_) {
    toml::table* t = &root;
    std::string rest = path;
    for (auto dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
      const std::string head = rest.substr(0, dot);
      if (!t->contains(head)) t->insert(head, toml::table{});
      t = t->get(head)->as_table();
      rest = rest.substr(dot + 1);
    }
    std::visit([&](const auto& x) { t->insert_or_assign(rest, x); }, v.value);
  }
  std::ostringstream os;
  os << root;
  return os.str();
}

}  // namespace segflow
