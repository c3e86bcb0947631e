// Reader of LAMMPS text dumps (`dump custom`, orthogonal boxes), for measuring LAMMPS runs with
// segflow's own probes. Every frame must carry id, type, radius, x, y, z, vx, vy, vz; fx, fy, fz
// and omegax, omegay, omegaz are read when present (wall loads need the forces). Anything else in
// the file is an error naming the file and line: a truncated or malformed dump is never half-read.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/vec3.hpp"

namespace segflow::dem::lammps {

struct DumpFrame {
  long timestep = 0;
  Vec3 lo, hi;                          // box bounds, m
  std::array<bool, 3> periodic{};       // "pp" on that axis
  std::vector<long> id;                 // sorted ascending
  std::vector<int> type;
  std::vector<double> radius;
  std::vector<Vec3> x, v, f, omega;     // f, omega empty when the dump lacks them
  bool has_forces() const { return !f.empty(); }
};

// All frames of one or more dump files, in file order then frame order; atoms sorted by id.
// Throws InputError "FILE:LINE: what" on any malformed, truncated or inconsistent input.
std::vector<DumpFrame> read_lammps_dumps(const std::vector<std::string>& paths);
std::vector<DumpFrame> read_lammps_dump(const std::string& path);

}  // namespace segflow::dem::lammps
