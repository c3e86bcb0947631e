# Continuum tests beyond the foundation's: the tumbler (geometry, IS boxes, transport, mass,
# bounds, mixing, fill, grid convergence, extremes, CLI outputs).
file(GLOB SEGFLOW_CONTINUUM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(continuum_tests ${SEGFLOW_CONTINUUM_TEST_SOURCES})
target_link_libraries(continuum_tests PRIVATE segflow::all GTest::gtest_main)
target_compile_definitions(continuum_tests PRIVATE SEGFLOW_BINARY="$<TARGET_FILE:segflow>" SEGFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(continuum_tests segflow)
include(GoogleTest)
gtest_discover_tests(continuum_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
