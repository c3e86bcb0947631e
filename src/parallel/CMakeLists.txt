# MPI sweeps (issue 16). OpenMPI is optional: without it the build works and `segflow sweep`
# refuses to run under mpirun (it would run the whole sweep once per rank). The sources are globbed
# by the top CMakeLists.txt (cmake/layers.cmake).
option(SEGFLOW_WITH_MPI "Distribute sweeps over MPI ranks when OpenMPI is installed" ON)
if(SEGFLOW_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(SEGFLOW_WITH_MPI AND MPI_CXX_FOUND)
  # MPI's headers and flags only for the one file that calls MPI: the rest of the library (and a
  # rebuild of it) does not depend on whether MPI is installed.
  get_target_property(_mpi_inc MPI::MPI_CXX INTERFACE_INCLUDE_DIRECTORIES)
  set_source_files_properties(mpi_sweep.cpp TARGET_DIRECTORY segflow_parallel PROPERTIES COMPILE_DEFINITIONS "SEGFLOW_HAVE_MPI=1;OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1"
                              INCLUDE_DIRECTORIES "${_mpi_inc}")
  target_link_libraries(segflow_parallel PUBLIC ${MPI_CXX_LIBRARIES})
  set(SEGFLOW_HAVE_MPI ON CACHE INTERNAL "segflow built with MPI sweeps")
  message(STATUS "segflow: MPI sweeps enabled (MPI ${MPI_CXX_VERSION})")
else()
  set(SEGFLOW_HAVE_MPI OFF CACHE INTERNAL "segflow built with MPI sweeps")
  message(STATUS "segflow: MPI not found (apt-get install libopenmpi-dev openmpi-bin): sweeps run on threads only")
endif()
