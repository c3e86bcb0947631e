// A LAMMPS data file (atom_style sphere) of a built segflow engine: atom id = engine index + 1,
// the type chosen by the scene's export, diameter, density (so that LAMMPS' mass is the engine's;
// or a stated density for walls), position, velocity and spin.
#pragma once
#include <string>
#include <vector>

#include "dem/engine.hpp"

namespace segflow::dem::lammps {

struct AtomTypes {
  int count = 0;                 // number of atom types
  std::vector<int> type;         // per particle, 1-based
  std::vector<double> density;   // per particle, kg/m^3
};

// Density that gives particle i the engine's mass.
double engine_density(const Engine& e, std::size_t i);

void write_data_file(const std::string& path, const Engine& e, const AtomTypes& t, const std::string& title);

// "%.17g": every double round-trips exactly through the deck and the data file.
std::string num(double v);

}  // namespace segflow::dem::lammps
