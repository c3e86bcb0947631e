// Initial states of the tumbler: see tumbler_initial.hpp.
#include "continuum/tumbler_initial.hpp"

#include <algorithm>
#include <cmath>

namespace segflow {
namespace {
constexpr int kCellSubsamples = 8;         // per layer cell side, for initial cell averages
constexpr std::size_t kBandSamples = 257;  // initial bed along a band

double bisect(double lo, double hi, auto&& too_low) {
  for (int it = 0; it < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    (too_low(mid) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

TumblerInitialState::TumblerInitialState(const StreamtubeGrid& grid, std::string state, std::string layout, double c0)
    : g_(grid), state_(std::move(state)), layout_(std::move(layout)), c0_(c0) {
  place_geometric_split();
  fill_bands();
}

void TumblerInitialState::place_geometric_split() {
  // Interface position giving species 1 the area fraction c0 of the section.
  const DrumSection& sec = g_.section();
  const double A = sec.area(), c0 = c0_;
  const bool seg = state_ == "segregated";
  if (layout_ == "horizontal") {
    // segregated: species 1 above y*, area(y > y*) = c0 A; inverted: below, area(y < y*) = c0 A.
    split_ = bisect(sec.h - sec.R, 0.0, [&](double y) {
      const double below = sec.area_in_rectangle(-sec.R, sec.R, sec.h - sec.R, y);
      return seg ? below < (1.0 - c0) * A : below < c0 * A;
    });
  } else if (layout_ == "halves") {
    // segregated: species 1 upstream, area(x < x*) = c0 A; inverted: downstream.
    split_ = bisect(-sec.R, sec.R, [&](double x) {
      const double left = sec.area_in_rectangle(-sec.R, x, sec.h - sec.R, 0.0);
      return seg ? left < c0 * A : left < (1.0 - c0) * A;
    });
  } else {
    // radial: quantile of the orbit radius over a uniform sampling of the section.
    std::vector<double> r;
    const int n = 400;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        const double x = -sec.R + (a + 0.5) * 2 * sec.R / n, y = (sec.h - sec.R) + (b + 0.5) * (sec.R - sec.h) / n;
        if (sec.contains(x, y)) r.push_back(g_.orbit_radius(x, y));
      }
    std::sort(r.begin(), r.end());
    const double frac = seg ? 1.0 - c0 : c0;  // segregated: species 2 (sinking) on the inner orbits
    split_ = r[std::min(r.size() - 1, static_cast<std::size_t>(frac * static_cast<double>(r.size())))];
  }
}

void TumblerInitialState::fill_bands() {
  const std::size_t nb = g_.bands();
  const double h = g_.section().h;
  bands_.assign(nb, std::vector<double>(kBandSamples));
  for (std::size_t k = 0; k < nb; ++k) {
    const double xe = g_.xi_centres()[g_.outflow_column(k)], r = g_.interface_radius(xe), ph = g_.half_angle(xe);
    for (std::size_t m = 0; m < kBandSamples; ++m) {
      const double u = static_cast<double>(m) / static_cast<double>(kBandSamples - 1);  // s / tau
      const double beta = ph * (1.0 - 2.0 * u);
      bands_[k][m] = at(r * std::sin(beta), h - r * std::cos(beta));
    }
  }
}

double TumblerInitialState::at(double x, double y) const {
  if (state_ == "mixed") return c0_;
  const bool seg = state_ == "segregated";
  bool species1;
  if (layout_ == "horizontal") species1 = seg ? y > split_ : y < split_;
  else if (layout_ == "halves") species1 = seg ? x < split_ : x > split_;
  else species1 = seg ? g_.orbit_radius(x, y) > split_ : g_.orbit_radius(x, y) < split_;
  return species1 ? 1.0 : 0.0;
}

double TumblerInitialState::core_at(double x, double y, double t) const {
  // The core turns rigidly: the point at angle beta came from beta + omega t.
  const double h = g_.section().h;
  const double r = std::hypot(x, y - h);
  const double beta = std::atan2(x, h - y) + std::fmod(g_.omega() * t, 2.0 * M_PI);
  return at(r * std::sin(beta), h - r * std::cos(beta));
}

std::vector<double> TumblerInitialState::state() const {
  const std::size_t n_layer = g_.cells(), nb = g_.bands();
  std::vector<double> c(n_layer + nb, c0_);
  if (state_ != "mixed") {
    // Area-weighted cell averages: at each xi sample, points spread over the cell's height.
    const int m = kCellSubsamples;
    const auto& ncol = g_.cells_per_column();
    const auto& xi_f = g_.xi_faces();
    const auto& dxi = g_.xi_widths();
    const double L = g_.section().L;
    for (std::size_t i = 0; i < g_.cells_along(); ++i)
      for (std::size_t j = 0; j < ncol[i]; ++j) {
        double sum = 0.0, wsum = 0.0;
        for (int a = 0; a < m; ++a) {
          const double xi = xi_f[i] + (a + 0.5) / m * dxi[i];
          const double y_top = g_.streamline_y(xi, g_.tube(i, j)), y_bot = g_.streamline_y(xi, g_.tube(i, j) + 1);
          const double h = y_top - y_bot;
          if (!(h > 0.0)) continue;
          for (int b = 0; b < m; ++b) sum += h * at(xi * L, y_bot + (b + 0.5) / m * h);
          wsum += m * h;
        }
        c[g_.cell(i, j)] = wsum > 0.0 ? sum / wsum : c0_;
      }
  }
  for (std::size_t k = 0; k < nb; ++k) {  // band means of the initial bed (trapezoid in s)
    const auto& v = bands_[k];
    double s = 0.5 * (v.front() + v.back());
    for (std::size_t m = 1; m + 1 < v.size(); ++m) s += v[m];
    c[n_layer + k] = s / static_cast<double>(v.size() - 1);
  }
  return c;
}

void TumblerInitialState::balance(const std::vector<double>& weights) {
  if (state_ == "mixed") return;
  auto model_mean = [&](double split) {
    split_ = split;
    fill_bands();
    const auto c = state();
    long double m = 0.0L, w = 0.0L;
    for (std::size_t i = 0; i < c.size(); ++i) {
      m += static_cast<long double>(weights[i]) * c[i];
      w += weights[i];
    }
    return static_cast<double>(m / w) - c0_;
  };
  const double geometric = split_, span = 0.2 * g_.section().R;
  double lo = geometric - span, hi = geometric + span;
  double f_lo = model_mean(lo), f_hi = model_mean(hi);
  if (f_lo * f_hi < 0.0) {
    for (int it = 0; it < 50; ++it) {
      const double mid = 0.5 * (lo + hi), f = model_mean(mid);
      if ((f < 0.0) == (f_lo < 0.0)) {
        lo = mid;
        f_lo = f;
      } else {
        hi = mid;
      }
    }
    model_mean(std::abs(f_lo) < std::abs(model_mean(hi)) ? lo : hi);
  } else {
    model_mean(geometric);
  }
}

}  // namespace segflow
