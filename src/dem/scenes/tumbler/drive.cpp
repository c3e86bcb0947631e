#include "dem/scenes/tumbler/drive.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace segflow::dem::scenes::tumbler {

Record rotate(Drum& dr, const Spec& s, const Observer& obs, long rot_steps, long sample_every, double t_layer0,
              Record& rec, ProgressBar& bar, long settle_steps, double revolutions, bool keep_regular) {
  Engine& eng = *dr.eng;
  const double T_rev = s.omega > 0 ? 2.0 * M_PI / s.omega : 0.0;
  const long total = settle_steps + rot_steps;
  Record regular = rec;
  while (rec.done < rot_steps) {
    const long todo = std::min(sample_every - rec.done % sample_every, rot_steps - rec.done);
    eng.run(todo);
    rec.done += todo;
    const bool on_grid = rec.done % sample_every == 0;
    if (keep_regular && !on_grid) regular = rec;
    sample(dr, s, obs, eng.time() - rec.t_rot0, t_layer0, rec);
    if (keep_regular && on_grid && rec.done >= rot_steps) regular = rec;
    std::ostringstream det;
    det.precision(3);
    det << "rev " << (eng.time() - rec.t_rot0) / T_rev << "/" << revolutions;
    bar.update(static_cast<double>(settle_steps + rec.done) / std::max<long>(total, 1), det.str());
  }
  return regular;
}

void replay_rotation(const SceneContext& ctx, Drum& dr, const Spec& s, const Observer& obs, double t_layer0,
                     Record& rec, Outcome& o) {
  double t = 0;
  while (ctx.replay(*dr.eng, t)) {
    sample(dr, s, obs, t, t_layer0, rec);
    ++o.replayed;
    o.t_end = t;
  }
}

}  // namespace segflow::dem::scenes::tumbler
