#include "case_input.hpp"

#include <string>
#include <vector>

#include "core/case.hpp"

namespace segflow::fuzz {

namespace {

// A schema with every key type, range kind and nesting level that segflow's schemas use.
Schema make_schema() {
  Schema s;
  s.add(string_key("geometry.kind", std::string("shear_cell"), {"shear_cell", "tumbler"}, "geometry"));
  s.add(real_key("geometry.height", "m", 0.135, 0.0, 10.0, "height", true));
  s.add(real_key("flow.pressure", "Pa", std::nullopt, 0.0, 1e7, "pressure"));
  s.add(int_key("numerics.cells", 50, 2, 100000, "cells"));
  s.add(bool_key("output.plots", true, "plots"));
  s.add(string_key("closure.model", std::string("constant"), {}, "model"));
  s.add_params("closure.params", {ParamSpec{"k", "-", 6.0, 0.0, 100.0, "k", true}});
  return s;
}

}  // namespace

void case_input(const std::uint8_t* data, std::size_t size) {
  const std::string all(reinterpret_cast<const char*>(data), size);
  const auto nul = all.find('\0');
  const std::string text = all.substr(0, nul);
  std::vector<Override> overrides;
  if (nul != std::string::npos) {
    std::string rest = all.substr(nul + 1), line;
    for (std::size_t a = 0; a <= rest.size();) {
      const auto b = std::min(rest.find('\n', a), rest.size());
      line = rest.substr(a, b - a);
      a = b + 1;
      if (line.empty()) continue;
      try {
        overrides.push_back(parse_override(line));
      } catch (const InputError&) {
      }
    }
  }
  static const Schema schema = make_schema();
  try {
    RawCase raw = RawCase::from_string(text, "fuzz.toml");
    raw.apply(overrides);
    (void)raw.peek_string("geometry.kind");
    const Case c = Case::resolve(raw, schema);
    (void)c.to_toml();
    (void)c.params_under("closure.params");
    if (c.given("flow.pressure")) (void)c.where("flow.pressure").str();
  } catch (const InputError& e) {
    (void)e.what();
  }
}

}  // namespace segflow::fuzz
