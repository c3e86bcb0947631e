// IS box quadrature of the tumbler: see tumbler_box_sampler.hpp.
#include "continuum/tumbler_box_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace segflow {
namespace {
constexpr int kSubsamples = 16;  // IS quadrature points per box side
}  // namespace

TumblerBoxSampler::TumblerBoxSampler(const StreamtubeGrid& grid, const TumblerBoxGrid& boxes) : g_(grid) {
  const std::size_t nb = g_.bands();
  const auto& tau = g_.band_transit();
  const DrumSection& sec = g_.section();
  const double a = boxes.box_size(), ds = a / kSubsamples, w = ds * ds;
  box_w_.assign(boxes.size(), 0.0);
  bin_s_.assign(nb, {});
  bed_w_.assign(nb, {});
  for (std::size_t k = 0; k < nb; ++k) {
    const double xe = g_.xi_centres()[g_.outflow_column(k)];
    const double arc = 2.0 * g_.half_angle(xe) * g_.interface_radius(xe);
    const auto nbins = static_cast<std::size_t>(std::max(16.0, std::ceil(arc / ds)));
    for (std::size_t n = 0; n < nbins; ++n) bin_s_[k].push_back((static_cast<double>(n) + 0.5) / static_cast<double>(nbins) * tau[k]);
  }
  std::map<std::pair<int, std::size_t>, double> layer;
  std::vector<std::map<std::pair<int, std::size_t>, double>> bed(nb);
  for (int q = 0; q <= boxes.q_max(); ++q)
    for (int p = boxes.p_min(); p <= boxes.p_max(); ++p) {
      const int b = boxes.box_of_square(p, q);
      if (b < 0) continue;
      for (int u = 0; u < kSubsamples; ++u)
        for (int v = 0; v < kSubsamples; ++v) {
          const double x = (p + (u + 0.5) / kSubsamples) * a, y = -(q + (v + 0.5) / kSubsamples) * a;
          if (!sec.contains(x, y)) continue;
          box_w_[static_cast<std::size_t>(b)] += w;
          const StreamtubeGrid::Source s = g_.locate(x, y);
          if (s.kind == StreamtubeGrid::Source::Layer) {
            layer[{b, s.cell}] += w;
          } else if (s.kind == StreamtubeGrid::Source::Core) {
            core_w_.push_back({b, x, y, w});
          } else {
            const auto nbins = bin_s_[s.cell].size();
            const auto bin = std::min(nbins - 1, static_cast<std::size_t>(s.s / tau[s.cell] * static_cast<double>(nbins)));
            bed[s.cell][{b, bin}] += w;
          }
        }
    }
  for (const auto& [key, wt] : layer) layer_w_.push_back({key.first, key.second, wt});
  for (std::size_t k = 0; k < nb; ++k)
    for (const auto& [key, wt] : bed[k]) bed_w_[k].push_back({key.first, key.second, wt});
}

std::vector<double> TumblerBoxSampler::concentrations(const double* c, double t, const BedDelayLine& bed,
                                                      const TumblerInitialState& initial, bool steady) const {
  std::vector<double> C(box_w_.size(), 0.0);
  for (const auto& e : layer_w_) C[static_cast<std::size_t>(e.box)] += e.w * c[e.cell];
  std::vector<double> v;
  for (std::size_t k = 0; k < g_.bands(); ++k) {
    const double c_out = c[g_.outflow_cell(k)];
    if (steady) v.assign(bin_s_[k].size(), c_out);
    else bed.along_band(k, t, bin_s_[k], c_out, v);
    for (const auto& e : bed_w_[k]) C[static_cast<std::size_t>(e.box)] += e.w * v[e.bin];
  }
  for (const auto& e : core_w_) C[static_cast<std::size_t>(e.box)] += e.w * initial.core_at(e.x, e.y, t);
  for (std::size_t b = 0; b < C.size(); ++b) C[b] /= box_w_[b];
  return C;
}

}  // namespace segflow
