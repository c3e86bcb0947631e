# The regression matrix (issue 12 §2-3): every matrix point's continuum side against its stored DEM
# reference (validation/matrix), label `matrix`; and the mass-consistent layer-bed exchange (D2).
file(GLOB SEGFLOW_MATRIX_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(matrix_tests ${SEGFLOW_MATRIX_TEST_SOURCES})
target_link_libraries(matrix_tests PRIVATE segflow::all GTest::gtest_main)
target_compile_definitions(matrix_tests PRIVATE SEGFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(matrix_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS matrix TIMEOUT 120)
