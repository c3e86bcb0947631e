# MPI sweeps end to end (issue 16): `mpirun -n 2 --oversubscribe segflow sweep` against the serial
# sweep. Built only when mpirun is installed and segflow was built with MPI.
find_program(SEGFLOW_MPIRUN mpirun)
if(SEGFLOW_MPIRUN AND SEGFLOW_HAVE_MPI)
  add_executable(segflow_mpi_tests test_mpi_sweep.cpp test_sweep_units.cpp)
  target_link_libraries(segflow_mpi_tests PRIVATE segflow::all GTest::gtest_main)
  target_compile_definitions(segflow_mpi_tests PRIVATE SEGFLOW_BINARY="$<TARGET_FILE:segflow>"
                             SEGFLOW_MPIRUN="${SEGFLOW_MPIRUN}")
  add_dependencies(segflow_mpi_tests segflow)
  include(GoogleTest)
  gtest_discover_tests(segflow_mpi_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS mpi TIMEOUT 180)
endif()
