// Every fuzz seed and every input that once crashed (tests/fuzz/regressions) goes through the
// fuzz target's code path in the ordinary suite: it must end in success or InputError.
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "case_input.hpp"

namespace {

TEST(FuzzRegressions, EveryKeptInputIsHandled) {
  int n = 0;
  for (const char* sub : {"corpus", "regressions"}) {
    const std::filesystem::path dir = std::filesystem::path(SEGFLOW_FUZZ_DIR) / sub;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      std::ifstream in(e.path(), std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      SCOPED_TRACE(e.path().string());
      EXPECT_NO_THROW(segflow::fuzz::case_input(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
      ++n;
    }
  }
  EXPECT_GE(n, 10);
}

}  // namespace
