// `mpirun -n K segflow sweep ...`: the sweep's points spread over MPI ranks with dynamic
// assignment. Rank 0 hands out work units (sweep_units.hpp) one at a time to whichever rank asks
// next and also runs units itself on a second thread; the other ranks ask, run, send back their
// CSV rows and ask again. Rank 0 alone holds the result; it concatenates the rows in unit order,
// which is the serial CSV row for row. A point's numerical failure stays in its row (as in the
// serial sweep); an input error or exception on any rank stops the hand-out and is reported by
// rank 0; anything that escapes calls MPI_Abort, so no rank waits for ever.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "continuum/sweep.hpp"

namespace segflow::parallel {

// The tabulated outcome of a sweep, serial or distributed: what `segflow sweep` writes.
struct SweepTable {
  bool root = true;  // false on ranks > 0, which write nothing and end with status 0
  std::vector<SweepAxis> axes;
  std::string csv;
  std::vector<std::uint8_t> ok;  // per point, row-major
  std::vector<double> IS;        // IS_steady per point (NaN when failed)
  bool periodic = false;         // IS is the period mean (SweepResult::periodic)
  long failed = 0;
  double wall_s = 0.0;
  int ranks = 1;
  std::size_t units = 0;
  std::vector<std::string> values(std::size_t point) const;  // the point's axis values
};
SweepTable table_of(const SweepResult& s);

// True when this process was started by an MPI launcher (mpirun/mpiexec, srun with PMI).
bool launched_by_mpi();
// True when segflow was built with MPI (CMake found OpenMPI).
bool built_with_mpi();

// Runs the sweep over MPI_COMM_WORLD (initialises and finalises MPI). `jobs` threads per rank.
// Throws InputError on rank 0 only; ranks > 0 return root = false and the job's exit code.
SweepTable run_sweep_mpi(const std::string& case_path, const std::vector<Override>& base,
                         const std::vector<SweepAxis>& axes, const ScaleRule& rule, int jobs, bool progress_bar);

}  // namespace segflow::parallel
