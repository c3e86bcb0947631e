// A pre-scan of case text that refuses nesting deeper than segflow's cases can use. toml++ parses
// table headers and dotted keys recursively, so `[a.a.a...]` thousands deep overflows the stack
// (SIGSEGV) before any error can be reported; this scan runs first and is iterative.
#pragma once
#include <string>

namespace segflow {

// Deepest nesting a case may use: the tables and arrays enclosing a value (header segments, the
// dots of its key, open arrays and inline tables). segflow's schemas need 2 ([closure.params]
// k = 1); the margin allows hand-written inline tables.
inline constexpr int kMaxCaseNesting = 32;

// Throws InputError at file:line:column of the first point deeper than kMaxCaseNesting.
void check_toml_nesting(const std::string& text, const std::string& label);

}  // namespace segflow
