#include "measure/tumbler_boxes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace segflow {

DrumSection DrumSection::from_fill(double R, double fill) {
  if (!(R > 0.0) || !(fill > 0.0 && fill < 1.0)) throw std::invalid_argument("drum section needs R > 0 and 0 < fill < 1");
  DrumSection s;
  s.R = R;
  s.fill = fill;
  // g(Theta) = Theta - sin(Theta) - 2 pi f is increasing on [0, 2 pi] (g' = 1 - cos >= 0).
  double lo = 0.0, hi = 2.0 * M_PI;
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mid - std::sin(mid) < 2.0 * M_PI * fill ? lo : hi) = mid;
  }
  s.Theta = 0.5 * (lo + hi);
  s.L = R * std::sin(0.5 * s.Theta);
  s.h = R * std::cos(0.5 * s.Theta);
  return s;
}

double DrumSection::area() const { return 0.5 * R * R * (Theta - std::sin(Theta)); }

double DrumSection::area_in_rectangle(double x0, double x1, double y0, double y1) const {
  y1 = std::min(y1, 0.0);  // F lies below the chord
  x0 = std::max(x0, -R);
  x1 = std::min(x1, R);
  if (!(x1 > x0) || !(y1 > y0)) return 0.0;
  // Height of the disk within [y0, y1] at abscissa x, integrated piecewise exactly: between the
  // breakpoints below, each of the two clamps is either a constant or h +- sqrt(R^2 - x^2),
  // whose antiderivative is S(x) = (x sqrt(R^2 - x^2) + R^2 asin(x/R)) / 2.
  auto s_of = [&](double x) { return std::sqrt(std::max(0.0, R * R - x * x)); };
  auto S = [&](double x) { return 0.5 * (x * s_of(x) + R * R * std::asin(std::clamp(x / R, -1.0, 1.0))); };
  std::vector<double> br{x0, x1};
  for (double y : {y0, y1}) {
    const double d = R * R - (y - h) * (y - h);
    if (d > 0.0) {
      const double r = std::sqrt(d);
      for (double x : {-r, r})
        if (x > x0 && x < x1) br.push_back(x);
    }
  }
  std::sort(br.begin(), br.end());
  double area = 0.0;
  for (std::size_t k = 0; k + 1 < br.size(); ++k) {
    const double a = br[k], b = br[k + 1];
    if (!(b > a)) continue;
    const double m = 0.5 * (a + b), sm = s_of(m);
    const bool top_is_y1 = h + sm > y1, bottom_is_y0 = h - sm < y0;
    const double top = top_is_y1 ? y1 : h + sm, bottom = bottom_is_y0 ? y0 : h - sm;
    if (!(top > bottom)) continue;
    const double ds = S(b) - S(a);  // integral of sqrt(R^2 - x^2)
    const double top_int = top_is_y1 ? y1 * (b - a) : h * (b - a) + ds;
    const double bottom_int = bottom_is_y0 ? y0 * (b - a) : h * (b - a) - ds;
    area += top_int - bottom_int;
  }
  return std::max(0.0, area);
}

TumblerBoxGrid::TumblerBoxGrid(const DrumSection& s, double a) : s_(s), a_(a) {
  if (!(a > 0.0)) throw std::invalid_argument("box size must be > 0");
  const double xmax = s.fill >= 0.5 ? s.R : s.L;  // widest extent of F
  p0_ = static_cast<int>(std::floor(-xmax / a));
  const int p1 = static_cast<int>(std::ceil(xmax / a));
  np_ = p1 - p0_;
  nq_ = static_cast<int>(std::ceil((s.R - s.h) / a));
  std::vector<double> piece(static_cast<std::size_t>(np_ * nq_), 0.0);
  auto idx = [&](int p, int q) { return static_cast<std::size_t>(q * np_ + (p - p0_)); };
  for (int q = 0; q < nq_; ++q)
    for (int p = p0_; p < p1; ++p)
      piece[idx(p, q)] = s.area_in_rectangle(p * a, (p + 1) * a, -(q + 1) * a, -q * a);
  square_box_.assign(piece.size(), -1);
  // Kept squares, numbered by (q, p) ascending.
  std::vector<std::pair<int, int>> kept;
  for (int q = 0; q < nq_; ++q)
    for (int p = p0_; p < p1; ++p)
      if (piece[idx(p, q)] >= 0.5 * a * a) {
        square_box_[idx(p, q)] = static_cast<int>(boxes_.size());
        TumblerBox b;
        b.area = piece[idx(p, q)];
        b.cx = (p + 0.5) * a;
        b.cy = -(q + 0.5) * a;
        b.squares.push_back({p, q});
        boxes_.push_back(b);
        kept.push_back({p, q});
      }
  if (boxes_.size() < 2)
    throw std::invalid_argument("box size " + std::to_string(a) + " m leaves fewer than 2 boxes with at least half their area in the fill");
  for (int q = 0; q < nq_; ++q)
    for (int p = p0_; p < p1; ++p) {
      const double A = piece[idx(p, q)];
      if (!(A > 0.0) || A >= 0.5 * a * a) continue;
      // Nearest kept square centre; kept is in (q, p) order, so the first minimum wins ties.
      double best = std::numeric_limits<double>::infinity();
      int best_box = -1;
      for (std::size_t k = 0; k < kept.size(); ++k) {
        const double dp = kept[k].first - p, dq = kept[k].second - q;
        const double d2 = dp * dp + dq * dq;
        if (d2 < best) {
          best = d2;
          best_box = static_cast<int>(k);
        }
      }
      square_box_[idx(p, q)] = best_box;
      boxes_[static_cast<std::size_t>(best_box)].area += A;
      boxes_[static_cast<std::size_t>(best_box)].squares.push_back({p, q});
    }
}

int TumblerBoxGrid::box_of_square(int p, int q) const {
  if (p < p0_ || p >= p0_ + np_ || q < 0 || q >= nq_) return -1;
  return square_box_[static_cast<std::size_t>(q * np_ + (p - p0_))];
}

int TumblerBoxGrid::box_of(double x, double y) const {
  if (!s_.contains(x, y)) return -1;
  const int p = static_cast<int>(std::floor(x / a_));
  const int q = std::max(0, static_cast<int>(std::floor(-y / a_)));
  return box_of_square(p, q);
}

}  // namespace segflow
