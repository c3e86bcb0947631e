// One fuzz input through the case parser and the command-line override path, exactly as
// `segflow check` takes them: TOML text, then (after a NUL byte) `--set` overrides one a line.
// Any outcome but success or InputError is a defect (an uncaught exception aborts the fuzzer).
#pragma once
#include <cstddef>
#include <cstdint>

namespace segflow::fuzz {

void case_input(const std::uint8_t* data, std::size_t size);

}  // namespace segflow::fuzz
