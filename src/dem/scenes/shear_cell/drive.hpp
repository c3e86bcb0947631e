// Scene shear_cell: the lid control (compaction, then CP drive or CV hold) and the stepping
// loop that samples into the Record.
#pragma once
#include "dem/scene.hpp"
#include "dem/scenes/probes.hpp"
#include "dem/scenes/shear_cell/record.hpp"

namespace segflow::dem::scenes::shear_cell {

// The lid's control state: lowered at a fixed speed until the bed carries P A (CP, then driven)
// or the gap is reached (CV); a viscous damper on a driven lid.
struct LidControl {
  bool descending = false;
  double load_ema = 0.0, t_handover = kNaN, lid_c = 0.0;
  void save(SceneState& st) const { st["lid"] = {descending ? 1.0 : 0.0, load_ema, t_handover}; }
  void load(const SceneState& st, Cell& cell, const Spec& sp) {
    auto it = st.find("lid");
    if (it == st.end() || it->second.size() != 3) throw InputError("checkpoint: no shear_cell lid state");
    descending = it->second[0] != 0.0;
    load_ema = it->second[1];
    t_handover = it->second[2];
    cell.eng->motion_group(cell.lid_group).driven = sp.cp && !descending;
  }
};

LidControl start_lid(Cell& cell, const Spec& sp, const Plan& g, double t_compress);
double lid_damping(const Case& c, const Cell& cell, const Spec& sp);

// The run's step counts, from the case (a restart may extend shear.strain).
struct Schedule {
  long total_steps = 0, sample_steps = 0;
  double t_settle = 0, t_compress = 0;
};

Schedule schedule(const Case& c, const Spec& sp, double dt);

// Compaction and shear up to the last step, sampling every sample_steps and at the end. Returns
// the record as it stood at the last regular sample, which is what a checkpoint keeps: a run
// restarted from it samples at the same steps as one that never stopped.
Record drive(Cell& cell, const Spec& sp, const Plan& g, const Schedule& sc, LidControl& lc, Record& rec,
             const SceneContext& ctx);

// Replay mode (SceneContext::replay): every state comes from the frame source, none is stepped;
// returns how many. The compaction ends at the first state whose lid does not descend at exactly
// the compaction speed; after it (CP) the lid atoms' forces carry the lid's drive, -P A - c v_y
// (as a LAMMPS dump of the exported deck has them), which is taken off the top-wall load.
long replay(Cell& cell, const Spec& sp, const Plan& g, const Schedule& sc, LidControl& lc, Record& rec,
            const SceneContext& ctx);

}  // namespace segflow::dem::scenes::shear_cell
