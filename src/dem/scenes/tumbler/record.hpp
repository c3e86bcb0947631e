// Scene tumbler: what is measured on the bed (the free surface, its frame, IS on the continuum's
// boxes) and what the rotation accumulates from it (the Record a checkpoint keeps), one sample at
// a time.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "dem/checkpoint.hpp"
#include "dem/scenes/probes.hpp"
#include "dem/scenes/tumbler/build.hpp"
#include "dem/scenes/tumbler/phase.hpp"
#include "measure/intensity.hpp"
#include "measure/tumbler_boxes.hpp"

namespace segflow::dem::scenes::tumbler {

struct Surface {
  double slope = kNaN, intercept = kNaN;  // lab y = intercept + slope x
  bool ok = false;
};
// Surface frame of measure/tumbler_boxes.hpp: x downstream along the chord, y up.
struct Frame {
  Vec3 o, ex, ey;
};

// What is measured on the bed: the free surface, its frame, and IS on the continuum's boxes.
class Observer {
 public:
  Observer(const Case& c, const Drum& dr, const Spec& s, double phi_bed, double fill);
  std::size_t boxes() const { return grid_->size(); }
  // The phase-average grid: 1 d columns over the drum's width, d/2 rows over its height, in the
  // surface frame (the drum axis at eta = h).
  PhaseLayout phase_layout() const;
  const TumblerBoxGrid& grid() const { return *grid_; }
  double box_size() const { return a_box_; }

  // Equivalent filled height of 1-d columns over the middle of the chord, fitted by a line.
  Surface surface() const;
  // The chord is the fitted surface direction at distance h from the drum axis.
  Frame frame_of(const Surface& sf) const;
  // IS of the labelled bed on the boxes of frame f, and the number of boxes used; the box
  // concentrations go to *keep.
  std::pair<Intensity, std::size_t> intensity(const Frame& f, const std::vector<std::uint8_t>& label,
                                              std::vector<double>* keep) const;

 private:
  const Drum& dr_;
  const Spec& s_;
  double phi_bed_;
  DrumSection sec_;
  double a_box_ = 0, v_box_min_ = 0;
  std::unique_ptr<TumblerBoxGrid> grid_;
};

// What the rotation accumulates: the IS / angle series, the last box concentrations and frame,
// the layer-profile sums at the centre of the surface, and where the rotation stands.
struct Record {
  std::vector<double> ts, IS, ISn, Cmean, theta_s, used_boxes, box_c_last;
  std::vector<double> lay_u, lay_n;
  Frame last_frame{};
  double t_rot0 = 0.0;
  long done = 0;  // rotation steps taken
  std::optional<PhaseAverage> phase;  // from the layer-averaging start on

  void save(SceneState& st) const {
    const std::pair<const char*, const std::vector<double>*> v[] = {
        {"ts", &ts}, {"IS", &IS}, {"ISn", &ISn}, {"Cmean", &Cmean}, {"theta_s", &theta_s},
        {"used_boxes", &used_boxes}, {"box_c_last", &box_c_last}, {"lay_u", &lay_u}, {"lay_n", &lay_n}};
    for (const auto& [k, p] : v) st[k] = *p;
    const Frame& f = last_frame;
    st["frame"] = {f.o.x, f.o.y, f.o.z, f.ex.x, f.ex.y, f.ex.z, f.ey.x, f.ey.y, f.ey.z};
    st["rotation"] = {t_rot0, static_cast<double>(done)};
    st["phase"] = phase->save();
  }
  void load(const SceneState& st) {
    auto get = [&](const char* k) {
      auto it = st.find(k);
      return it == st.end() ? std::vector<double>{} : it->second;
    };
    const std::pair<const char*, std::vector<double>*> v[] = {
        {"ts", &ts}, {"IS", &IS}, {"ISn", &ISn}, {"Cmean", &Cmean}, {"theta_s", &theta_s},
        {"used_boxes", &used_boxes}, {"box_c_last", &box_c_last}, {"lay_u", &lay_u}, {"lay_n", &lay_n}};
    const std::size_t nlb = lay_u.size(), nb = box_c_last.size();
    for (const auto& [k, p] : v) *p = get(k);
    const std::vector<double> f = get("frame"), r = get("rotation");
    if (lay_u.size() != nlb || lay_n.size() != nlb || box_c_last.size() != nb || f.size() != 9 || r.size() != 2)
      throw InputError("checkpoint: the tumbler state does not match the case");
    last_frame = {{f[0], f[1], f[2]}, {f[3], f[4], f[5]}, {f[6], f[7], f[8]}};
    t_rot0 = r[0];
    done = static_cast<long>(r[1]);
    // A checkpoint written before the phase averages existed has none: they start at the restart
    // (validation/matrix/run_dem.sh --extend continues the session-5 matrix runs that way).
    if (!st.count("phase")) return;
    try {
      phase->load(get("phase"));
    } catch (const std::invalid_argument&) {
      throw InputError("checkpoint: the tumbler's phase averages do not match the case (tumbler.phase_bins, size)");
    }
  }
};

// Layer profile at the centre of the surface: downstream velocity in depth bins below the chord.
constexpr double kLayerBin = 0.5, kLayerStrip = 2.0;  // in d

// Appends one sample (t: time since the rotation started) to `rec`; from t_layer0 on also to the
// layer profile and the phase averages. A sample whose free surface cannot be fitted is skipped.
void sample(const Drum& dr, const Spec& s, const Observer& obs, double t, double t_layer0, Record& rec);

}  // namespace segflow::dem::scenes::tumbler
