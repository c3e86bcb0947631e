// Issue 17.1: nesting thousands deep overflowed toml++'s recursion (SIGSEGV). It must be refused
// with exit 2 at its file:line:column, while every nesting a case really uses still parses.
#include <fstream>
#include <string>

#include "tests/cli_run.hpp"
#include "core/case.hpp"
#include "core/toml_depth.hpp"

namespace segflow {
namespace {

std::string dotted(int depth) {
  std::string s = "a";
  for (int i = 1; i < depth; ++i) s += ".a";
  return s;
}

std::string message_of(const std::string& text) {
  try {
    RawCase::from_string(text, "deep.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DeepNesting, TableHeaderThirtyThousandDeepIsRefusedWithPosition) {
  const std::string m = message_of("x = 1\n[" + dotted(30000) + "]\n");
  EXPECT_NE(m.find("deep.toml:2:"), std::string::npos) << m;
  EXPECT_NE(m.find("nesting deeper than 32"), std::string::npos) << m;
}

TEST(DeepNesting, DottedKeyAndInlineTablesAreRefused) {
  EXPECT_NE(message_of(dotted(30000) + " = 1\n").find("deep.toml:1:"), std::string::npos);
  std::string inl = "v = ";
  for (int i = 0; i < 200; ++i) inl += "{a = ";
  inl += "1" + std::string(200, '}') + "\n";
  EXPECT_NE(message_of(inl).find("nesting deeper"), std::string::npos);
  EXPECT_NE(message_of("[[" + dotted(5000) + "]]\n").find("deep.toml:1:"), std::string::npos);
}

TEST(DeepNesting, LimitIsExactAndStringsCommentsAndFloatsDoNotCount) {
  // kMaxCaseNesting levels parse; one more does not.
  EXPECT_NO_THROW(check_toml_nesting("[" + dotted(kMaxCaseNesting) + "]\n", "f"));
  EXPECT_THROW(check_toml_nesting("[" + dotted(kMaxCaseNesting + 1) + "]\n", "f"), InputError);
  // A value under a 20-segment header with a 13-segment key sits in 32 tables; 14 make 33.
  EXPECT_NO_THROW(check_toml_nesting("[" + dotted(20) + "]\n" + dotted(13) + " = 1\n", "f"));
  EXPECT_THROW(check_toml_nesting("[" + dotted(20) + "]\n" + dotted(14) + " = 1\n", "f"), InputError);
  const std::string many_dots(5000, '.');
  EXPECT_NO_THROW(check_toml_nesting("s = \"" + many_dots + "\"\n# " + many_dots + "\nt = '''\n[" + dotted(99) +
                                         "]\n'''\nx = 1.5\n[closure.params]\nk = 0.25\n",
                                     "f"));
  // An array-of-tables header is one level, not an array plus a table.
  EXPECT_NO_THROW(check_toml_nesting("[[" + dotted(kMaxCaseNesting) + "]]\n", "f"));
}

TEST(DeepNesting, CommandLineOverrideIsRefused) {
  RawCase rc = RawCase::from_string("[geometry]\nkind = \"shear_cell\"\n", "c.toml");
  std::string v;
  for (int i = 0; i < 40; ++i) v += "{a = ";
  v += "1" + std::string(40, '}');
  try {
    rc.apply({{"geometry.kind", v}});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--set geometry.kind"), std::string::npos) << e.what();
  }
}

class DeepNestingCli : public test::TempDirTest {};

TEST_F(DeepNestingCli, CheckExitsTwoNotSignal) {
  std::ofstream(dir_ / "deep.toml") << "[" << dotted(30000) << "]\n";
  const auto r = test::run_segflow("check deep.toml", dir_);
  EXPECT_EQ(r.signal, 0) << r.output;
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("deep.toml:1:"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace segflow
