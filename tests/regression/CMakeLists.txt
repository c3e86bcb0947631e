# Regression tests against stored reference data (validation/*): the continuum tumbler's steady IS
# against the DEM drum (validation/tumbler_dem). Fast: they read the reference, they do not rerun DEM.
file(GLOB SEGFLOW_REGRESSION_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(regression_tests ${SEGFLOW_REGRESSION_TEST_SOURCES})
target_link_libraries(regression_tests PRIVATE segflow::all GTest::gtest_main)
target_compile_definitions(regression_tests PRIVATE SEGFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(regression_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
