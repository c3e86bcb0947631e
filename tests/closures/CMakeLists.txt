# Closure library tests: hand-computed values per model, registry-wide consistency, shape,
# critical-frequency framework, the I sweep, one shear-cell run per closure, and the CLI
# (`segflow closure`, `segflow describe`, run through the built binary).
file(GLOB SEGFLOW_CLOSURE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(closure_tests ${SEGFLOW_CLOSURE_TEST_SOURCES})
target_link_libraries(closure_tests PRIVATE segflow::all GTest::gtest_main)
target_compile_definitions(closure_tests PRIVATE SEGFLOW_BINARY="$<TARGET_FILE:segflow>" SEGFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(closure_tests segflow)
include(GoogleTest)
gtest_discover_tests(closure_tests DISCOVERY_TIMEOUT 60)
