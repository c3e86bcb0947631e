// Scene tumbler: the rotation, stepped by the engine and sampled into the Record, or replayed
// from a frame source (SceneContext::replay: the LAMMPS import measures dumps so).
#pragma once
#include <string>
#include <vector>

#include "dem/scene.hpp"
#include "dem/scenes/tumbler/record.hpp"
#include "io/progress.hpp"

namespace segflow::dem::scenes::tumbler {

// What the run knows beside the Record, for its summary.
struct Outcome {
  double fill = 0, phi_bed = 0, is_rand = kNaN, is_rand_sd = kNaN, T_rev = 0, wall_s = 0;
  double t_end = 0;   // time since the rotation started at the last state
  long replayed = 0;  // states measured in replay mode (0: the scene stepped itself)
  std::vector<std::string> warnings;
};

// Rotation up to rot_steps, sampling every sample_every steps and at the end. Returns the record
// as it stood at the last regular sample (what a checkpoint keeps; see the shear cell).
Record rotate(Drum& dr, const Spec& s, const Observer& obs, long rot_steps, long sample_every, double t_layer0,
              Record& rec, ProgressBar& bar, long settle_steps, double revolutions, bool keep_regular);

// Replay mode (SceneContext::replay): the states after the first come from the frame source.
void replay_rotation(const SceneContext& ctx, Drum& dr, const Spec& s, const Observer& obs, double t_layer0,
                     Record& rec, Outcome& o);

}  // namespace segflow::dem::scenes::tumbler
