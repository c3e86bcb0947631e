# The continuum baffled drum (issue 13 §2): the baffle's kinematics (divergence-free through the
# cut, bed untouched), mass and bounds through a cut, the periodic solve, bad input, and the
# kinematics against the stored DEM phase averages of validation/baffle. Label `baffle`.
file(GLOB SEGFLOW_BAFFLE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(baffle_tests ${SEGFLOW_BAFFLE_TEST_SOURCES})
target_link_libraries(baffle_tests PRIVATE segflow::all GTest::gtest_main)
target_compile_definitions(baffle_tests PRIVATE SEGFLOW_BINARY="$<TARGET_FILE:segflow>" SEGFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(baffle_tests segflow)
include(GoogleTest)
gtest_discover_tests(baffle_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS baffle TIMEOUT 300)
