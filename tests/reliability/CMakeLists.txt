# Reliability: hostile inputs, full disks, bad destinations, stray temporaries, extremes of the
# declared ranges. Fast (seconds); label `reliability`, also run under the sanitizers (.ci/run).
file(GLOB SEGFLOW_RELIABILITY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(segflow_reliability_tests ${SEGFLOW_RELIABILITY_SOURCES} ${PROJECT_SOURCE_DIR}/tests/fuzz/case_input.cpp)
target_include_directories(segflow_reliability_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/fuzz)
target_link_libraries(segflow_reliability_tests PRIVATE segflow::all GTest::gtest_main)
target_compile_definitions(segflow_reliability_tests PRIVATE SEGFLOW_BINARY="$<TARGET_FILE:segflow>"
                           SEGFLOW_FUZZ_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz"
                           SEGFLOW_SOURCE_CASES="${PROJECT_SOURCE_DIR}/cases")
add_dependencies(segflow_reliability_tests segflow)
include(GoogleTest)
gtest_discover_tests(segflow_reliability_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS reliability)
