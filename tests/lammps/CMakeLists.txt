# The LAMMPS bridge (issue 16): the dump reader always; export -> lmp -> measure end to end when
# Debian's lammps package (the `lmp` binary) and mpirun are installed.
include(GoogleTest)
add_executable(segflow_lammps_tests test_dump_reader.cpp)
target_link_libraries(segflow_lammps_tests PRIVATE segflow::all GTest::gtest_main)
gtest_discover_tests(segflow_lammps_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS lammps)
find_program(SEGFLOW_LMP lmp)
find_program(SEGFLOW_MPIRUN mpirun)
if(SEGFLOW_LMP AND SEGFLOW_MPIRUN)
  add_executable(segflow_lammps_roundtrip test_lammps_roundtrip.cpp)
  target_link_libraries(segflow_lammps_roundtrip PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
  target_include_directories(segflow_lammps_roundtrip PRIVATE ${PROJECT_SOURCE_DIR})  # tests/cli_run.hpp
  target_compile_definitions(segflow_lammps_roundtrip PRIVATE SEGFLOW_BINARY="$<TARGET_FILE:segflow>"
                             SEGFLOW_LMP="${SEGFLOW_LMP}" SEGFLOW_MPIRUN="${SEGFLOW_MPIRUN}")
  add_dependencies(segflow_lammps_roundtrip segflow)
  gtest_discover_tests(segflow_lammps_roundtrip DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "lammps;dem" TIMEOUT 400)
endif()
