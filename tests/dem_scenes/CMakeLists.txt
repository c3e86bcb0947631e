# DEM scene tests (issue 6): small soft systems, single-threaded (results do not depend on the
# thread count; for ~1000 particles a thread fork costs more than it saves). ~2-3 min in Release.
file(GLOB SEGFLOW_DEM_SCENE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(segflow_dem_scene_tests ${SEGFLOW_DEM_SCENE_TEST_SOURCES})
target_link_libraries(segflow_dem_scene_tests PRIVATE segflow::all GTest::gtest_main)
target_compile_definitions(segflow_dem_scene_tests PRIVATE SEGFLOW_CASES_DIR="${CMAKE_SOURCE_DIR}/cases")
include(GoogleTest)
gtest_discover_tests(segflow_dem_scene_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dem_scenes TIMEOUT 300)
