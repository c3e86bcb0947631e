// The one registry template (core/registry.hpp): a name registered twice is refused, at add()
// and, for the static Registration every plug-in file uses, by ending the program with the name.
#include <gtest/gtest.h>

#include <string>

#include "core/registry.hpp"

namespace segflow {
namespace {

struct TestEntry {  // a plug-in kind of its own, so that no real registry is touched
  std::string name;
  std::string description;
};
struct OtherEntry {
  std::string name;
  std::string description;
};

TEST(Registry, ANameAddedTwiceIsRefusedAndTheFirstEntryKept) {
  auto& r = NamedRegistry<TestEntry>::instance();
  r.add({"twice", "first"});
  try {
    r.add({"twice", "second"});
    FAIL() << "the second registration of 'twice' was accepted";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("'twice' is registered twice"), std::string::npos) << e.what();
  }
  ASSERT_NE(r.find("twice"), nullptr);
  EXPECT_EQ(r.find("twice")->description, "first");
  EXPECT_EQ(r.names().size(), 1u);
}

TEST(Registry, AStaticRegistrationOfATakenNameEndsTheProgramNamingIt) {
  EXPECT_EXIT(
      {
        NamedRegistry<OtherEntry>::Registration a({"copied", "original plug-in"});
        NamedRegistry<OtherEntry>::Registration b({"copied", "its copy, not renamed"});
      },
      ::testing::ExitedWithCode(70), "internal error: registry: the name 'copied' is registered twice");
}

}  // namespace
}  // namespace segflow
