// Case files: a schema declared in code, a TOML parser that checks every key against it, and
// the fully resolved case (every key, defaults filled) that is stored with the output.
#pragma once
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/error.hpp"
#include "core/params.hpp"

namespace segflow {

enum class KeyType { Real, Int, String, Bool };
const char* to_string(KeyType t);

using KeyValue = std::variant<double, long, std::string, bool>;

struct KeySpec {
  std::string path;  // "table.key"
  KeyType type = KeyType::Real;
  std::string unit;  // "-" for dimensionless, "" for strings
  std::optional<KeyValue> default_value;  // none -> optional key without default (unset)
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  std::vector<std::string> allowed;  // for strings; empty = any
  std::string doc;

  std::string expectation() const;  // "a real in (0, inf) m", "one of: a, b"
};

// Builder helpers keep schema declarations one line per key.
KeySpec real_key(std::string path, std::string unit, std::optional<double> def, double min,
                 double max, std::string doc, bool min_exclusive = false);
KeySpec int_key(std::string path, std::optional<long> def, long min, long max, std::string doc);
KeySpec string_key(std::string path, std::optional<std::string> def,
                   std::vector<std::string> allowed, std::string doc);
KeySpec bool_key(std::string path, bool def, std::string doc);

class Schema {
 public:
  void add(KeySpec k);
  void add_table_doc(const std::string& table, std::string doc);
  // Declares registered-model parameters as Real keys under `table`.
  void add_params(const std::string& table, const std::vector<ParamSpec>& params);
  const KeySpec* find(const std::string& path) const;
  std::vector<std::string> keys_in(const std::string& table) const;
  std::vector<std::string> tables() const;
  const std::vector<KeySpec>& keys() const { return keys_; }
  std::string reference_markdown() const;  // generated key reference

 private:
  std::vector<KeySpec> keys_;
  std::map<std::string, std::string> table_docs_;
};

// One `--set table.key=value` from the command line.
struct Override {
  std::string path;
  std::string value;
};
Override parse_override(const std::string& text);  // "a.b=1" -> {a.b, 1}

// Raw TOML values and their positions, before the schema is chosen (the schema may depend on
// e.g. `geometry.kind` and `closure.model`).
class RawCase {
 public:
  static RawCase from_file(const std::string& path);
  static RawCase from_string(const std::string& text, const std::string& label);
  void apply(const std::vector<Override>& overrides);
  // A string key's value before validation, e.g. to pick a model; nullopt when absent.
  std::optional<std::string> peek_string(const std::string& path) const;
  const std::string& file() const { return file_; }

  struct Entry {
    KeyValue value;
    KeyType type;
    SourcePos where;
  };
  const std::map<std::string, Entry>& entries() const { return entries_; }
  const std::vector<std::string>& tables_seen() const { return tables_; }
  std::map<std::string, SourcePos> table_pos;

  // A `--set T.model=X` (or `T.kind`) that changed the file's choice: the keys the file gives for
  // its own model under T are not the new model's. For each such selector, the file's keys under
  // T that `schema` does not know are dropped; returns one warning per selector naming them.
  std::vector<std::string> drop_keys_of_replaced_models(const Schema& schema);

 private:
  std::string file_;
  std::map<std::string, Entry> entries_;
  std::vector<std::string> tables_;
  std::map<std::string, std::string> overridden_;  // --set path -> the file's value ("" if none)
  std::map<std::string, bool> from_file_;          // entry path -> came from the file
};

class Case {
 public:
  // Validates every raw entry against the schema: unknown keys, types, ranges, allowed values.
  // Keys of a model replaced by --set are dropped first (RawCase::drop_keys_of_replaced_models);
  // the warnings say which.
  static Case resolve(RawCase raw, const Schema& schema);
  const std::vector<std::string>& warnings() const { return warnings_; }

  double real(const std::string& path) const;
  long integer(const std::string& path) const;
  const std::string& str(const std::string& path) const;
  bool boolean(const std::string& path) const;
  bool has(const std::string& path) const;         // has a value (given or default)
  bool given(const std::string& path) const;       // set by the user (file or --set)
  SourcePos where(const std::string& path) const;  // position of the user's value
  // All Real keys under `table` that the user gave, for registry-model construction.
  ParamValues params_under(const std::string& table) const;
  const std::string& file() const { return file_; }
  std::string to_toml() const;  // the fully resolved case
  // A defaulted Real key whose value came from elsewhere (a parameter set): the resolved case then
  // states the value the run used, so reloading it reproduces the run. Given keys are left alone.
  void restate_default(const std::string& path, double used);
  const Schema& schema() const { return schema_; }
  // Error at the position of `path` (or the file, when defaulted).
  [[noreturn]] void fail(const std::string& path, const std::string& message) const;

 private:
  struct Value {
    KeyValue value;
    bool given = false;
    SourcePos where;
  };
  const Value& at(const std::string& path, KeyType expected) const;
  std::string file_;
  Schema schema_;
  std::map<std::string, Value> values_;
  std::vector<std::string> warnings_;
};

}  // namespace segflow
