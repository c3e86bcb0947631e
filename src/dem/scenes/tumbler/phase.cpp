#include "dem/scenes/tumbler/phase.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/segment_scan.hpp"

namespace segflow::dem::scenes {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kBaffleSums = 5;  // tip xi, tip eta, root xi, root eta, count
}  // namespace

int phase_bin(double angle, int phases) {
  const double turn = 2.0 * M_PI;
  double a = std::fmod(angle, turn);
  if (a < 0) a += turn;
  return std::min(phases - 1, static_cast<int>(std::floor(a / turn * phases)));
}

PhaseAverage::PhaseAverage(const PhaseLayout& l) : l_(l) {
  if (l.phases < 1 || l.columns < 1 || l.rows < 2 || !(l.xi_half > 0) || !(l.eta_hi > l.eta_lo) || !(l.slice > 0))
    throw std::invalid_argument("PhaseAverage: empty or inverted grid");
  const std::size_t nc = static_cast<std::size_t>(l.phases) * l.columns * l.rows;
  vol_.assign(nc, 0.0);
  uvol_.assign(nc, 0.0);
  wvol_.assign(nc, 0.0);
  n_.assign(l.phases, 0.0);
  is_.assign(l.phases, 0.0);
  ang_.assign(l.phases, 0.0);
  baf_.assign(static_cast<std::size_t>(l.phases) * kBaffleSums, 0.0);
}

void PhaseAverage::add_sample(int p, double IS, double angle, double tx, double ty, double rx, double ry) {
  n_[p] += 1;
  is_[p] += IS;
  ang_[p] += angle;
  if (!std::isfinite(tx)) return;
  double* b = &baf_[static_cast<std::size_t>(p) * kBaffleSums];
  b[0] += tx;
  b[1] += ty;
  b[2] += rx;
  b[3] += ry;
  b[4] += 1;
}

void PhaseAverage::add_particle(int p, double xi, double eta, double u, double w, double v) {
  const int i = static_cast<int>(std::floor((xi + l_.xi_half) / cell_width()));
  const int k = static_cast<int>(std::floor((eta - l_.eta_lo) / cell_height()));
  if (i < 0 || i >= l_.columns || k < 0 || k >= l_.rows) return;
  const std::size_t c = cell(p, i, k);
  vol_[c] += v;
  uvol_[c] += u * v;
  wvol_[c] += w * v;
}

std::vector<double> PhaseAverage::phi(int p) const {
  std::vector<double> out(static_cast<std::size_t>(l_.columns) * l_.rows, kNaN);
  if (n_[p] == 0) return out;
  const double cv = n_[p] * cell_width() * cell_height() * l_.slice;
  for (int i = 0; i < l_.columns; ++i)
    for (int k = 0; k < l_.rows; ++k) out[i * l_.rows + k] = vol_[cell(p, i, k)] / cv;
  return out;
}

std::vector<double> PhaseAverage::per_volume(int p, const std::vector<double>& sums) const {
  std::vector<double> out(static_cast<std::size_t>(l_.columns) * l_.rows, kNaN);
  for (int i = 0; i < l_.columns; ++i)
    for (int k = 0; k < l_.rows; ++k)
      if (vol_[cell(p, i, k)] > 0) out[i * l_.rows + k] = sums[cell(p, i, k)] / vol_[cell(p, i, k)];
  return out;
}

std::vector<double> PhaseAverage::u(int p) const { return per_volume(p, uvol_); }

std::vector<double> PhaseAverage::w(int p) const { return per_volume(p, wvol_); }

// Per column, top down: the surface where phi first reaches phi_ref / 2 (linear between cell
// centres; an empty cell counts as phi = 0), the layer base where the downstream velocity first
// turns from positive to non-positive below it (linear zero crossing), and the solid flux of the
// cells whose centres lie above that base.
PhaseLayer PhaseAverage::layer(int p) const {
  const std::vector<double> ph = phi(p), uu = u(p);
  const int R = l_.rows;
  const double half = 0.5 * l_.phi_ref, dh = cell_height();
  PhaseLayer L;
  for (int i = 0; i < l_.columns; ++i) {
    auto phi_at = [&](int k) { return std::isfinite(ph[i * R + k]) ? ph[i * R + k] : 0.0; };
    double s = kNaN, base = kNaN, q = kNaN;
    int ks = -1;
    for (int k = R - 1; k >= 0 && ks < 0; --k)
      if (phi_at(k) >= half) ks = k;
    if (ks == R - 1) s = l_.eta_hi;
    if (ks >= 0 && ks < R - 1)
      s = eta_centre(ks) + dh * (phi_at(ks) - half) / (phi_at(ks) - phi_at(ks + 1));
    int kb = -1;  // first cell at or below the surface cell with u <= 0 after a u > 0 above it
    for (int k = ks, seen = 0; k >= 0 && kb < 0 && ks >= 0; --k) {
      const double x = uu[i * R + k];
      if (!std::isfinite(x)) continue;
      if (x > 0) seen = k + 1;  // row above + 1
      else if (seen) kb = k;
    }
    if (kb >= 0) {
      int ka = kb + 1;
      while (!std::isfinite(uu[i * R + ka])) ++ka;  // the positive cell above
      const double ua = uu[i * R + ka], ub = uu[i * R + kb];
      base = eta_centre(kb) + (eta_centre(ka) - eta_centre(kb)) * (-ub) / (ua - ub);
      q = 0;
      for (int k = ks; k > kb; --k)
        if (eta_centre(k) > base && std::isfinite(uu[i * R + k])) q += phi_at(k) * uu[i * R + k] * dh;
    }
    L.xi.push_back(xi_centre(i));
    L.surface.push_back(s);
    L.thickness.push_back(std::isfinite(base) && std::isfinite(s) ? s - base : kNaN);
    L.flux.push_back(q);
  }
  return L;
}

double PhaseAverage::is_mean(int p) const { return n_[p] > 0 ? is_[p] / n_[p] : kNaN; }
double PhaseAverage::angle_mean(int p) const { return n_[p] > 0 ? ang_[p] / n_[p] : kNaN; }

std::vector<double> PhaseAverage::baffle(int p) const {
  const double* b = &baf_[static_cast<std::size_t>(p) * kBaffleSums];
  if (b[4] == 0) return {kNaN, kNaN, kNaN, kNaN};
  return {b[0] / b[4], b[1] / b[4], b[2] / b[4], b[3] / b[4]};
}

// The mean baffle sampled from root to tip; the layer's surface and base at each point linear
// between column centres (constant beyond the outer ones). The depth fraction is the eta extent
// of the points inside the layer over the layer thickness at their mean xi, at most 1.
BaffleCut PhaseAverage::cut(int p) const {
  const double kN = std::numeric_limits<double>::quiet_NaN();
  BaffleCut c{kN, kN, 0.0};
  const std::vector<double> b = baffle(p);
  if (!std::isfinite(b[0])) return c;
  const PhaseLayer L = layer(p);
  auto at = [&](const std::vector<double>& v, double x) {
    const double f = std::clamp((x + l_.xi_half) / cell_width() - 0.5, 0.0, l_.columns - 1.0);
    const int i = std::min(static_cast<int>(f), std::max(0, l_.columns - 2));
    const double t = f - i;
    return t > 0 ? (1 - t) * v[i] + t * v[i + 1] : v[i];
  };
  constexpr int kScan = 400;
  const SegmentBandScan in = scan_segment(b[2], b[3], b[0], b[1], kScan, [&](double x, double y) {
    const double s = at(L.surface, x), th = at(L.thickness, x);
    return std::isfinite(s) && std::isfinite(th) && !(y >= s || y <= s - th);
  });
  if (in.n == 0) return c;
  c.xi_from = in.x_from;
  c.xi_to = in.x_to;
  c.depth_fraction = std::min(1.0, (in.y_hi - in.y_lo) / at(L.thickness, in.x_sum / in.n));
  return c;
}

PeriodIS PhaseAverage::period_is() const {
  PeriodIS r;
  r.min = std::numeric_limits<double>::infinity();
  r.max = -r.min;
  double sum = 0;
  for (int p = 0; p < l_.phases; ++p) {
    if (n_[p] == 0) continue;
    const double m = is_mean(p);
    sum += m;
    r.min = std::min(r.min, m);
    r.max = std::max(r.max, m);
    ++r.phases_used;
  }
  if (r.phases_used == 0) return {kNaN, kNaN, kNaN, 0};
  r.mean = sum / r.phases_used;
  return r;
}

std::vector<double> PhaseAverage::save() const {
  std::vector<double> v;
  for (const auto* a : {&vol_, &uvol_, &wvol_, &n_, &is_, &ang_, &baf_}) v.insert(v.end(), a->begin(), a->end());
  return v;
}

void PhaseAverage::load(const std::vector<double>& v) {
  std::size_t at = 0;
  const std::size_t need = 3 * vol_.size() + 3 * n_.size() + baf_.size();
  if (v.size() != need) throw std::invalid_argument("PhaseAverage: saved sums do not match the layout");
  for (auto* a : {&vol_, &uvol_, &wvol_, &n_, &is_, &ang_, &baf_}) {
    std::copy(v.begin() + at, v.begin() + at + a->size(), a->begin());
    at += a->size();
  }
}

}  // namespace segflow::dem::scenes
