// Scene shear_cell: what a run accumulates (time series, intruder heights, steady-window
// profile sums) and one sample of every series.
#pragma once
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dem/checkpoint.hpp"
#include "dem/scenes/shear_cell/build.hpp"

namespace segflow::dem::scenes::shear_cell {

struct Series {
  std::string name, unit, doc;
  std::vector<double> v;
};

// What the run accumulates: the time series, the intruder heights with the core edges of each
// sample, and the steady-window profile sums over fixed bins from the bottom surface up.
struct Record {
  std::vector<Series> S = {
      {"t", "s", "time", {}},
      {"strain", "-", "U t / H_nominal", {}},
      {"gap", "m", "distance between the wall surfaces H", {}},
      {"pressure_top", "Pa", "normal stress on the top wall, F_y/A", {}},
      {"pressure_bottom", "Pa", "normal stress on the bottom wall, -F_y/A", {}},
      {"shear_stress_top", "Pa", "shear stress on the top wall, -F_x/A", {}},
      {"shear_stress_bottom", "Pa", "shear stress on the bottom wall, F_x/A", {}},
      {"mu_eff", "-", "tau/P on the top wall (src/physics.md §6)", {}},
      {"phi", "-", "solid fraction of the core slab (exact sphere-slab volumes)", {}},
      {"z", "-", "mean contacts per bulk particle in the core (rattlers included)", {}},
      {"z_nonrattler", "-", "mean contacts per non-rattler bulk particle in the core, rattler contacts removed", {}},
      {"rattler_fraction", "-", "fraction of core bulk particles that are rattlers (< 2 contacts, iterated)", {}},
      {"z_intruder", "-", "mean contacts per intruder in the core", {}},
      {"temperature", "m^2/s^2", "granular temperature 1/3 <|v - v_mean(y)|^2> of core bulk particles", {}},
      {"shear_rate", "1/s", "local shear rate: slope of the binned v_x(y) over the core", {}},
      {"pressure_core", "Pa", "normal stress sigma_yy in the core (method of planes, contact + kinetic)", {}},
      {"shear_stress_core", "Pa", "shear stress tau_xy in the core (method of planes, contact + kinetic)", {}},
      {"mu_core", "-", "tau_xy / sigma_yy in the core", {}},
      {"inertia_number", "-", "I = gamma_dot d sqrt(rho/P) from the sample's local values", {}},
      {"intruder_mean_y", "m", "mean intruder height above the bottom wall surface", {}},
      {"intruders_in_core", "-", "number of intruders in the core", {}},
  };
  std::vector<double> intr_y;  // samples x n_intr
  std::vector<double> core_lo, core_hi;
  double bw = 0;
  int n_bins = 0;
  std::vector<double> acc_count, acc_vx, acc_vol, acc_T, acc_Tn;
  double acc_samples = 0;
  // States from SceneContext::replay (drive.hpp) rather than stepped: they hold no contact
  // history, so the core stress (method of planes, needs the tangential springs) is NaN and I
  // uses the top-wall pressure.
  bool replayed = false;

  Record(const Case& c, const Spec& sp, const Plan& g) {
    bw = c.real("shear.bin_width") * sp.d;
    n_bins = std::max(2, static_cast<int>(std::ceil((std::max(g.y_t0, g.y_t_target) - g.y_b) / bw)));
    for (auto* v : {&acc_count, &acc_vx, &acc_vol, &acc_T, &acc_Tn}) v->assign(n_bins, 0.0);
  }
  std::vector<double>& col(const std::string& n) {
    for (auto& x : S)
      if (x.name == n) return x.v;
    throw std::logic_error("series " + n);
  }
  void save(SceneState& st) const {
    for (const auto& x : S) st["series." + x.name] = x.v;
    st["intruder_y"] = intr_y;
    st["core_lo"] = core_lo;
    st["core_hi"] = core_hi;
    st["acc_count"] = acc_count;
    st["acc_vx"] = acc_vx;
    st["acc_vol"] = acc_vol;
    st["acc_T"] = acc_T;
    st["acc_Tn"] = acc_Tn;
    st["acc_samples"] = {acc_samples};
  }
  void load(const SceneState& st) {
    auto get = [&](const std::string& k) {
      auto it = st.find(k);
      return it == st.end() ? std::vector<double>{} : it->second;
    };
    for (auto& x : S) x.v = get("series." + x.name);
    intr_y = get("intruder_y");
    core_lo = get("core_lo");
    core_hi = get("core_hi");
    for (auto [v, k] : {std::pair{&acc_count, "acc_count"}, {&acc_vx, "acc_vx"}, {&acc_vol, "acc_vol"},
                        {&acc_T, "acc_T"}, {&acc_Tn, "acc_Tn"}}) {
      *v = get(k);
      if (static_cast<int>(v->size()) != n_bins) throw InputError(std::string("checkpoint: shear_cell state ") + k + " does not match the case");
    }
    acc_samples = get("acc_samples").at(0);
  }
};

// Appends one sample of every series at time t to `rec` (and, after t_settle, to the profile
// sums). A replayed state's lid forces include the lid's drive, lid_drive (N along y), which is
// taken off the top-wall load.
void sample(const Cell& cell, const Spec& sp, const Plan& g, double t, double t_settle, Record& rec,
            double lid_drive = 0.0);

}  // namespace segflow::dem::scenes::shear_cell
