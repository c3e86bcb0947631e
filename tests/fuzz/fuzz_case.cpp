// libFuzzer target: the case parser and the `--set` override path (case_input.hpp).
#include "case_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  segflow::fuzz::case_input(data, size);
  return 0;
}
