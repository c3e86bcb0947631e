# The LAMMPS bridge (issue 16): the dump reader always; export -> lmp -> measure end to end when
# Debian's lammps package (the `lmp` binary) is installed.
add_executable(segflow_lammps_tests test_dump_reader.cpp)
target_link_libraries(segflow_lammps_tests PRIVATE segflow::core GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(segflow_lammps_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS lammps)
