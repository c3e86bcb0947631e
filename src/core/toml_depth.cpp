#include "core/toml_depth.hpp"

#include "core/error.hpp"

namespace segflow {

namespace {

// Lexical state outside of which brackets, braces and dots are structure.
enum class Str { None, Basic, Literal, MultiBasic, MultiLiteral };

struct Scanner {
  const std::string& s;
  std::size_t i = 0;
  int line = 1, col = 1;
  bool line_start = true;  // only whitespace seen on this line so far

  bool at(std::size_t k, const char* lit) const { return s.compare(k, std::char_traits<char>::length(lit), lit) == 0; }
  void advance(std::size_t n = 1) {
    for (std::size_t k = 0; k < n && i < s.size(); ++k, ++i) {
      if (s[i] == '\n') {
        ++line;
        col = 1;
        line_start = true;
      } else {
        ++col;
      }
    }
  }
  // Skips a string that starts at i; returns false at an unterminated one (toml++ reports it).
  bool skip_string() {
    const bool basic = s[i] == '"';
    const char* triple = basic ? "\"\"\"" : "'''";
    if (at(i, triple)) {
      advance(3);
      while (i < s.size() && !at(i, triple)) advance(basic && s[i] == '\\' ? 2 : 1);
      advance(3);
      while (i < s.size() && s[i] == (basic ? '"' : '\'')) advance();  // up to two quotes may close it
      return true;
    }
    advance();
    while (i < s.size() && s[i] != (basic ? '"' : '\'') && s[i] != '\n') advance(basic && s[i] == '\\' ? 2 : 1);
    if (i >= s.size() || s[i] == '\n') return false;
    advance();
    return true;
  }
};

}  // namespace

void check_toml_nesting(const std::string& text, const std::string& label) {
  Scanner sc{text};
  int header = 0;   // segments of the last [table] header
  int open = 0;     // arrays and inline tables open in values
  int dots = 0;     // dots in the current key (or value) run: the tables it opens
  bool in_header = false;
  auto fail_if_deep = [&] {
    if (header + open + dots > kMaxCaseNesting)
      throw InputError(SourcePos{label, sc.line, sc.col}, "",
                       "nesting deeper than " + std::to_string(kMaxCaseNesting) +
                           " levels (table headers, dotted keys, arrays and inline tables together); segflow's "
                           "schemas need at most 2, e.g. [closure.params] k = 1");
  };
  while (sc.i < text.size()) {
    const char ch = text[sc.i];
    if (ch == '"' || ch == '\'') {
      if (!sc.skip_string()) return;
      sc.line_start = false;
      continue;
    }
    if (ch == '#') {
      while (sc.i < text.size() && text[sc.i] != '\n') sc.advance();
      continue;
    }
    const bool was_line_start = sc.line_start;
    if (ch != ' ' && ch != '\t' && ch != '\r' && ch != '\n') sc.line_start = false;
    switch (ch) {
      case '[':
        if (open == 0 && was_line_start) {  // [table] or [[array of tables]]
          in_header = true;
          header = 0;
          dots = 0;
          if (sc.at(sc.i, "[[")) sc.advance();
        } else {
          ++open;
          dots = 0;
        }
        break;
      case ']':
        if (in_header) {
          header = dots + 1;
          in_header = false;
          if (sc.at(sc.i, "]]")) sc.advance();
        } else if (open > 0) {
          --open;
        }
        dots = 0;
        break;
      case '{': ++open; dots = 0; break;
      case '}': if (open > 0) --open; dots = 0; break;
      case '.': ++dots; break;
      case '=': case ',': case '\n': dots = 0; break;
      default: break;
    }
    fail_if_deep();
    sc.advance();
  }
}

}  // namespace segflow
