#include "dem/lammps/data_file.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/error.hpp"

namespace segflow::dem::lammps {

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

double engine_density(const Engine& e, std::size_t i) {
  const double r = e.radii()[i];
  return e.masses()[i] / (4.0 / 3.0 * M_PI * r * r * r);
}

void write_data_file(const std::string& path, const Engine& e, const AtomTypes& t, const std::string& title) {
  std::ofstream f(path);
  if (!f) throw InputError("cannot write '" + path + "'");
  const Domain& d = e.domain();
  f << "LAMMPS data file: " << title << " (written by segflow dem export)\n\n"
    << e.size() << " atoms\n" << t.count << " atom types\n\n"
    << num(d.lo.x) << " " << num(d.hi.x) << " xlo xhi\n"
    << num(d.lo.y) << " " << num(d.hi.y) << " ylo yhi\n"
    << num(d.lo.z) << " " << num(d.hi.z) << " zlo zhi\n\nAtoms # sphere\n\n";
  const auto& x = e.positions();
  for (std::size_t i = 0; i < e.size(); ++i)
    f << i + 1 << " " << t.type[i] << " " << num(2.0 * e.radii()[i]) << " " << num(t.density[i]) << " " << num(x[i].x)
      << " " << num(x[i].y) << " " << num(x[i].z) << "\n";
  f << "\nVelocities\n\n";
  const auto& v = e.velocities();
  const auto& w = e.angular_velocities();
  for (std::size_t i = 0; i < e.size(); ++i)
    f << i + 1 << " " << num(v[i].x) << " " << num(v[i].y) << " " << num(v[i].z) << " " << num(w[i].x) << " "
      << num(w[i].y) << " " << num(w[i].z) << "\n";
  if (!f) throw InputError("error writing '" + path + "'");
}

}  // namespace segflow::dem::lammps
