#include "cli/rank_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "io/png_image.hpp"

namespace segflow::cli {
namespace {

std::string num(double v, const char* f = "%.3g") {
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

const Rgb kPalette[] = {{0.80, 0.10, 0.10}, {0.10, 0.30, 0.80}, {0.10, 0.60, 0.20}, {0.60, 0.20, 0.70},
                        {0.90, 0.50, 0.00}, {0.30, 0.30, 0.30}};

struct Panel {
  double x, y, w, h;
};

// One closure: IS (linear) against f/f_crit (log10), a dashed-looking grey line at f/f_crit = 1.
void draw_panel(Canvas& cv, const Panel& p, const ClosureRank& c, const std::vector<double>& IS,
                const std::vector<int>& group) {
  double x0 = INFINITY, x1 = -INFINITY, y1 = 0.0;
  for (std::size_t i = 0; i < IS.size(); ++i) {
    if (!std::isfinite(c.general[i]) || c.general[i] <= 0.0) continue;
    x0 = std::min(x0, std::log10(c.general[i]));
    x1 = std::max(x1, std::log10(c.general[i]));
    y1 = std::max(y1, IS[i]);
  }
  x0 = std::min(x0, 0.0) - 0.1;  // keep f/f_crit = 1 in view
  x1 = std::max(x1, 0.0) + 0.1;
  y1 = y1 > 0.0 ? 1.1 * y1 : 0.5;
  auto px = [&](double v) { return p.x + (std::log10(v) - x0) / (x1 - x0) * p.w; };
  auto py = [&](double v) { return p.y + p.h - v / y1 * p.h; };
  cv.stroke_polyline({{p.x, p.y}, {p.x, p.y + p.h}, {p.x + p.w, p.y + p.h}}, {0, 0, 0}, 1.0);
  for (int k = static_cast<int>(std::ceil(x0)); k <= static_cast<int>(std::floor(x1)); ++k) {
    const double sx = px(std::pow(10.0, k));
    cv.stroke_polyline({{sx, p.y + p.h}, {sx, p.y + p.h + 4}}, {0, 0, 0});
    cv.text(sx - 10, p.y + p.h + 15, "1e" + std::to_string(k), 9);
  }
  const double one = px(1.0);
  for (double yy = p.y; yy < p.y + p.h; yy += 8) cv.stroke_polyline({{one, yy}, {one, yy + 4}}, {0.5, 0.5, 0.5});
  for (int k = 0; k <= 2; ++k) {
    const double v = y1 * k / 2.0;
    cv.stroke_polyline({{p.x - 4, py(v)}, {p.x, py(v)}}, {0, 0, 0});
    cv.text(p.x - 34, py(v) + 3, num(v, "%.2f"), 9);
  }
  cv.text(p.x + p.w - 50, p.y + p.h + 28, "f/f_crit", 10);
  cv.text(p.x - 30, p.y - 6, "IS", 10);
  for (std::size_t i = 0; i < IS.size(); ++i)
    if (std::isfinite(c.general[i]) && c.general[i] > 0.0)
      cv.circle(px(c.general[i]), py(IS[i]), 3, kPalette[group[i] % 6], 1.5);
  cv.text(p.x + 4, p.y - 6,
          "#" + std::to_string(c.rank) + " " + c.closure + "  r_s = " + num(c.stats.r_s, "%.3f") + " +- " +
              num(c.stats.se, "%.2f") + ", p = " + num(c.stats.p_value, "%.2g"),
          10);
}

}  // namespace

void save_rank_plot(const std::string& path, const std::vector<RankPoint>& points, const RankResult& r) {
  std::vector<const ClosureRank*> ranked;
  for (const auto& c : r.closures)
    if (c.ranked) ranked.push_back(&c);
  const int n = std::max<int>(1, static_cast<int>(ranked.size()));
  const int cols = std::min(3, n), rows = (n + cols - 1) / cols;
  const int pw = 300, ph = 200, mx = 60, my = 50, top = 60;
  Canvas cv(cols * (pw + mx) + 20, top + rows * (ph + my) + 20);
  cv.text(10, 20, "segflow rank: steady IS against f/f_crit (Eq. 3-4, Eq. 3-11 pressure), dashed: f/f_crit = 1", 13);
  // Colour groups: the distinct density ratios rho_light/rho_heavy of the points.
  std::map<long, int> groups;
  std::vector<int> group;
  std::vector<double> IS;
  for (const auto& p : points) {
    const double rb = std::min(p.rho1, p.rho2) / std::max(p.rho1, p.rho2);
    const long key = std::lround(rb * 1000.0);
    group.push_back(groups.emplace(key, static_cast<int>(groups.size())).first->second);
    IS.push_back(p.IS);
  }
  double lx = 10;
  for (const auto& [key, g] : groups) {
    cv.circle(lx + 4, 40, 3, kPalette[g % 6], 1.5);
    cv.text(lx + 12, 44, "rho_l/rho_h = " + num(key / 1000.0), 11);
    lx += 130;
  }
  for (int k = 0; k < static_cast<int>(ranked.size()); ++k) {
    const Panel p{mx + static_cast<double>(k % cols) * (pw + mx), top + 20 + static_cast<double>(k / cols) * (ph + my),
                  static_cast<double>(pw), static_cast<double>(ph) - 20};
    draw_panel(cv, p, *ranked[k], IS, group);
  }
  cv.save(path);
}

}  // namespace segflow::cli
