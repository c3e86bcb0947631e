# DEM verification: contact laws against closed-form theory, conservation, determinism, restart.
# Kept under ~60 s in a Release build on 2 cores.
file(GLOB SEGFLOW_DEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(segflow_dem_tests ${SEGFLOW_DEM_TEST_SOURCES})
target_link_libraries(segflow_dem_tests PRIVATE segflow::all GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(segflow_dem_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dem)

# The command line end to end: exit status, message and no partial output on bad input.
if(TARGET segflow)
  add_test(NAME dem_cli_impact
           COMMAND ${CMAKE_COMMAND} -DSEGFLOW=$<TARGET_FILE:segflow>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dem_cli_impact.h5
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.cmake)
  set_tests_properties(dem_cli_impact PROPERTIES LABELS dem)
endif()
