#include <cmath>
#include <cstdlib>

#include "parallel/mpi_sweep.hpp"

namespace segflow::parallel {

std::vector<std::string> SweepTable::values(std::size_t point) const {
  std::vector<std::string> v(axes.size());
  for (std::size_t ax = axes.size(); ax-- > 0;) {
    v[ax] = axes[ax].values[point % axes[ax].values.size()];
    point /= axes[ax].values.size();
  }
  return v;
}

SweepTable table_of(const SweepResult& s) {
  SweepTable t;
  t.axes = s.axes;
  t.csv = sweep_csv(s);
  t.periodic = s.periodic;
  for (const auto& p : s.points) {
    t.ok.push_back(p.ok);
    t.IS.push_back(p.ok ? p.result.IS_steady : NAN);
    t.failed += !p.ok;
  }
  t.wall_s = s.wall_s;
  return t;
}

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

}  // namespace segflow::parallel
