# segflow rank (issue 13 §3): Spearman statistics, f/f_crit per closure, the rank table's CSV
# reader and writer, and the CLI (through the built binary: inputs, errors, CSV/JSON/PNG output).
file(GLOB SEGFLOW_RANK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(rank_tests ${SEGFLOW_RANK_TEST_SOURCES})
target_link_libraries(rank_tests PRIVATE segflow::all GTest::gtest_main)
target_compile_definitions(rank_tests PRIVATE SEGFLOW_BINARY="$<TARGET_FILE:segflow>"
                           SEGFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(rank_tests segflow)
include(GoogleTest)
gtest_discover_tests(rank_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS rank)
