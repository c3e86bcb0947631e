# libFuzzer target for the case parser and the --set path (configure with clang and
# -DSEGFLOW_FUZZ=ON; .ci/fuzz runs it for a bounded time). It links the core layer library
# (segflow::core, the only layer this build tree makes), instrumented like the target itself,
# so it builds in seconds and follows core's sources without a list here.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SEGFLOW_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ (apt-get install clang)")
endif()
set(_fuzz_flags -g -O1 -fsanitize=address,undefined -fno-sanitize-recover=undefined)
target_compile_options(segflow_core PRIVATE ${_fuzz_flags} -fsanitize=fuzzer-no-link)
add_executable(segflow_fuzz_case fuzz_case.cpp case_input.cpp)
target_compile_options(segflow_fuzz_case PRIVATE ${_fuzz_flags} -fsanitize=fuzzer)
target_link_options(segflow_fuzz_case PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(segflow_fuzz_case PRIVATE segflow::core)
