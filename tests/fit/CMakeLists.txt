# segflow fit: the rheology fits (recovery, standard-error calibration, continuity at I_c), the
# CSV and HDF5 readers, and the CLI (run through the built binary).
file(GLOB SEGFLOW_FIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(fit_tests ${SEGFLOW_FIT_TEST_SOURCES})
target_link_libraries(fit_tests PRIVATE segflow::all GTest::gtest_main)
target_compile_definitions(fit_tests PRIVATE SEGFLOW_BINARY="$<TARGET_FILE:segflow>"
                           SEGFLOW_CASES_DIR="${PROJECT_SOURCE_DIR}/cases" SEGFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(fit_tests segflow)
include(GoogleTest)
gtest_discover_tests(fit_tests DISCOVERY_TIMEOUT 60)
