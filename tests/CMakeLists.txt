find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB SEGFLOW_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(segflow_tests ${SEGFLOW_CORE_TESTS})
target_link_libraries(segflow_tests PRIVATE segflow::core GTest::gtest_main)
target_compile_definitions(segflow_tests PRIVATE SEGFLOW_BINARY="$<TARGET_FILE:segflow>"
                           SEGFLOW_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(segflow_tests segflow)
gtest_discover_tests(segflow_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
foreach(sub closures dem dem_scenes continuum fit reliability rank)
  file(GLOB _sub_sources ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/*.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt AND _sub_sources)
    add_subdirectory(${sub})
  endif()
endforeach()
add_subdirectory(regression)  # steady IS against stored DEM references (validation/tumbler_dem)

# Case names must resolve after `cmake --install`, from the installed share/segflow/cases.
add_test(NAME install_tree_resolves_named_cases
         COMMAND bash -c "set -e; p=$(mktemp -d); cmake --install '${PROJECT_BINARY_DIR}' --prefix \"$p\" >/dev/null; \
cd /; \"$p/bin/segflow\" check shear_cell | grep -q \"$p/share/segflow/cases/shear_cell.toml\"; rm -rf \"$p\"")
add_subdirectory(mpi)  # mpirun sweeps against the serial sweep (issue 16), when OpenMPI is installed
add_subdirectory(lammps)  # LAMMPS dump reader and export/import round trip (issue 16)
