# libFuzzer target for the case parser and the --set path (configure with clang and
# -DSEGFLOW_FUZZ=ON; .ci/fuzz runs it for a bounded time). It links only the core layer's
# parsing sources, so it builds in seconds.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SEGFLOW_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ (apt-get install clang)")
endif()
add_executable(segflow_fuzz_case fuzz_case.cpp case_input.cpp
               ${PROJECT_SOURCE_DIR}/src/core/case.cpp ${PROJECT_SOURCE_DIR}/src/core/toml_depth.cpp
               ${PROJECT_SOURCE_DIR}/src/core/error.cpp ${PROJECT_SOURCE_DIR}/src/core/params.cpp)
target_include_directories(segflow_fuzz_case PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(segflow_fuzz_case PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(segflow_fuzz_case PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(segflow_fuzz_case PRIVATE tomlplusplus::tomlplusplus)
