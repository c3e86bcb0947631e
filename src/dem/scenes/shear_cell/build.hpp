// Scene shear_cell: the lattice plan and the built cell (walls, fins, lid, bed, intruders).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dem/engine.hpp"
#include "dem/scenes/shear_cell/spec.hpp"

namespace segflow::dem::scenes::shear_cell {

// The wall lattices (spacing ~0.8 d) and the loose body-centred fill lattice (nearest neighbours
// 1.08 d_max apart, phi ~ 0.4) above the bottom fins: square layers of side a, a/2 apart, every
// other layer shifted by (a/2, a/2).
struct Plan {
  double dw = 0;
  int nwx = 0, nwz = 0;
  double ax = 0, az = 0, jitter = 0;
  int n_fin_layers = 0;
  double fin_step = 0, y_b = 0;  // y_b: bottom wall surface (centres at 0)
  double dmax = 0, s = 0;
  int nlx = 0, nlz = 0;          // half spacings (even, so that the shifted layers stay periodic)
  double slx = 0, slz = 0, layer_dy = 0;
  long n_total = 0, per_layer = 0, layers = 0;
  double y_fill0 = 0, y_fill1 = 0, y_t0 = 0, y_lid_c0 = 0, y_t_target = 0;
};

Plan plan_cell(const Spec& sp);

// The built cell. The lid is one motion group: lowered at a fixed speed first (a controlled
// compaction), then (CP) a driven body pushed by P A, or (CV) held at the set gap.
struct Cell {
  std::unique_ptr<Engine> eng;
  std::vector<int> bottom, lid, bulk_ids, intr_ids;
  int lid_group = -1, lid_ref = -1;
  double lid_y_start = 0, lid_ref_offset = 0, lid_mass = 0;
  std::vector<std::uint8_t> is_bulk, is_intr, is_free;
  std::vector<std::string> warnings;
  double top_surface(const Plan& g) const {
    return eng->positions()[lid_ref].y - lid_ref_offset - 0.5 * g.dw;
  }
};

Cell build_cell(const Case& c, const Spec& sp, const Plan& g);
// Sets the modified-gravity body forces (at build, or from intruder.force_from_strain: drive.cpp).
void apply_intruder_force(Cell& cell, const Spec& sp);

}  // namespace segflow::dem::scenes::shear_cell
