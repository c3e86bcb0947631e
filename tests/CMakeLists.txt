find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB SEGFLOW_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(segflow_tests ${SEGFLOW_CORE_TESTS})
target_link_libraries(segflow_tests PRIVATE segflow::all GTest::gtest_main)
target_compile_definitions(segflow_tests PRIVATE SEGFLOW_BINARY="$<TARGET_FILE:segflow>"
                           SEGFLOW_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(segflow_tests segflow)
gtest_discover_tests(segflow_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
# Every folder with a CMakeLists.txt is a test group (a new group is a new folder); fuzz/ is the
# separate clang build of .ci/fuzz. regression/: steady IS against stored DEM references
# (validation/tumbler_dem); mpi/: mpirun sweeps against the serial sweep, when OpenMPI is
# installed; lammps/: the LAMMPS dump reader and export/import round trip.
file(GLOB _groups CONFIGURE_DEPENDS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(group IN LISTS _groups)
  get_filename_component(name ${group} NAME)
  if(IS_DIRECTORY ${group} AND EXISTS ${group}/CMakeLists.txt AND NOT name STREQUAL "fuzz")
    add_subdirectory(${name})
  endif()
endforeach()

# Case names must resolve after `cmake --install`, from the installed share/segflow/cases.
add_test(NAME install_tree_resolves_named_cases
         COMMAND bash -c "set -e; p=$(mktemp -d); cmake --install '${PROJECT_BINARY_DIR}' --prefix \"$p\" >/dev/null; \
cd /; \"$p/bin/segflow\" check shear_cell | grep -q \"$p/share/segflow/cases/shear_cell.toml\"; rm -rf \"$p\"")
# The layering check itself (cmake/check_layers.cmake) on a scratch tree.
add_test(NAME layers.upward_include_is_refused_with_file_line_and_rule
         COMMAND ${CMAKE_COMMAND} -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/layers_scratch
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers_test.cmake)
