#include "io/png_image.hpp"

#include <algorithm>
#include <cairo.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <unistd.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace segflow {

Rgb colour_map(double c) {
  c = std::clamp(c, 0.0, 1.0);
  const Rgb blue{0.13, 0.35, 0.75}, white{0.97, 0.97, 0.97}, red{0.80, 0.15, 0.15};
  const Rgb& a = c < 0.5 ? blue : white;
  const Rgb& b = c < 0.5 ? white : red;
  const double s = c < 0.5 ? 2 * c : 2 * c - 1;
  return {a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])};
}

struct Canvas::Impl {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
};

Canvas::Canvas(int width, int height) : impl_(std::make_unique<Impl>()), w_(width), h_(height) {
  impl_->surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  impl_->cr = cairo_create(impl_->surface);
  cairo_set_source_rgb(impl_->cr, 1, 1, 1);
  cairo_paint(impl_->cr);
  cairo_select_font_face(impl_->cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
}

Canvas::~Canvas() {
  cairo_destroy(impl_->cr);
  cairo_surface_destroy(impl_->surface);
}

void Canvas::fill_polygon(const std::vector<std::pair<double, double>>& pts, Rgb c) {
  if (pts.size() < 3) return;
  cairo_t* cr = impl_->cr;
  cairo_move_to(cr, pts[0].first, pts[0].second);
  for (std::size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr, pts[i].first, pts[i].second);
  cairo_close_path(cr);
  cairo_set_source_rgb(cr, c[0], c[1], c[2]);
  // A hairline of the same colour hides the seams between adjacent cells.
  cairo_fill_preserve(cr);
  cairo_set_line_width(cr, 0.6);
  cairo_stroke(cr);
}

void Canvas::stroke_polyline(const std::vector<std::pair<double, double>>& pts, Rgb c, double width, bool closed) {
  if (pts.size() < 2) return;
  cairo_t* cr = impl_->cr;
  cairo_move_to(cr, pts[0].first, pts[0].second);
  for (std::size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr, pts[i].first, pts[i].second);
  if (closed) cairo_close_path(cr);
  cairo_set_source_rgb(cr, c[0], c[1], c[2]);
  cairo_set_line_width(cr, width);
  cairo_stroke(cr);
}

void Canvas::circle(double x, double y, double r, Rgb c, double width) {
  cairo_t* cr = impl_->cr;
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, r, 0, 2 * M_PI);
  cairo_set_source_rgb(cr, c[0], c[1], c[2]);
  cairo_set_line_width(cr, width);
  cairo_stroke(cr);
}

void Canvas::text(double x, double y, const std::string& s, double size, Rgb c) {
  cairo_t* cr = impl_->cr;
  cairo_set_font_size(cr, size);
  cairo_set_source_rgb(cr, c[0], c[1], c[2]);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
}

double Canvas::text_width(const std::string& s, double size) const {
  cairo_t* cr = impl_->cr;
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e{};
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

void Canvas::colour_bar(double x, double y, double w, double h, const std::string& low, const std::string& high) {
  const int steps = 64;
  for (int i = 0; i < steps; ++i) {
    const double y0 = y + h * (1.0 - (i + 1.0) / steps), y1 = y + h * (1.0 - static_cast<double>(i) / steps);
    fill_polygon({{x, y0}, {x + w, y0}, {x + w, y1}, {x, y1}}, colour_map((i + 0.5) / steps));
  }
  stroke_polyline({{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}, {0, 0, 0}, 1.0, true);
  text(x + w + 4, y + 10, high, 11);
  text(x + w + 4, y + h, low, 11);
}

void Canvas::save(const std::string& path) const {
  cairo_surface_flush(impl_->surface);
  write_atomically(path, [&](const std::string& tmp) {
    if (cairo_surface_write_to_png(impl_->surface, tmp.c_str()) != CAIRO_STATUS_SUCCESS)
      throw OutputError("cannot write PNG '" + path + "' (disk full or directory not writable?)");
  });
}

namespace {
std::string tick_label(double v) {
  char buf[32];
  if (v != 0 && (std::abs(v) < 1e-3 || std::abs(v) >= 1e4)) std::snprintf(buf, sizeof buf, "%.1e", v);
  else std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// The legend, sized to its longest label, on a white box in the corner of the plot area
// [x0, x1] x [y0, y1] that covers fewest data points: never clipped by the canvas edge.
void draw_legend(Canvas& cv, const std::vector<PlotSeries>& series,
                 const std::vector<std::vector<std::pair<double, double>>>& pts, double x0, double y0, double x1, double y1) {
  double lw = 0.0;
  int rows = 0;
  for (const auto& s : series)
    if (!s.label.empty()) lw = std::max(lw, cv.text_width(s.label, 11)), ++rows;
  if (rows == 0) return;
  const double bw = std::min(lw + 36.0, x1 - x0), bh = 16.0 * rows + 8.0;
  double bx = x1 - bw, by = y0;
  for (int best = -1, k = 0; k < 4; ++k) {
    const double cx = k % 2 ? x0 : x1 - bw, cy = k < 2 ? y0 : y1 - bh;
    int inside = 0;
    for (const auto& ps : pts)
      for (const auto& [x, y] : ps) inside += x > cx - 4 && x < cx + bw + 4 && y > cy - 4 && y < cy + bh + 4;
    if (best < 0 || inside < best) best = inside, bx = cx, by = cy;
  }
  cv.fill_polygon({{bx, by}, {bx + bw, by}, {bx + bw, by + bh}, {bx, by + bh}}, {1, 1, 1});
  cv.stroke_polyline({{bx, by}, {bx + bw, by}, {bx + bw, by + bh}, {bx, by + bh}}, {0.6, 0.6, 0.6}, 0.8, true);
  int row = 0;
  for (const auto& s : series) {
    if (s.label.empty()) continue;
    const double ly = by + 16 + 16 * row++;
    cv.stroke_polyline({{bx + 6, ly - 4}, {bx + 26, ly - 4}}, s.colour, 2.0);
    cv.text(bx + 30, ly, s.label, 11);
  }
}
}  // namespace

void save_line_plot(const std::string& path, const std::vector<PlotSeries>& series, const std::string& xlabel,
                    const std::string& ylabel, const std::string& title, bool log_x, bool log_y) {
  const int W = 720, H = 480, L = 80, R = 30, T = 48, B = 60;
  Canvas cv(W, H);
  auto tx = [&](double v) { return log_x ? std::log10(std::max(v, 1e-300)) : v; };
  auto ty = [&](double v) { return log_y ? std::log10(std::max(v, 1e-300)) : v; };
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, tx(s.x[i])); x1 = std::max(x1, tx(s.x[i]));
      y0 = std::min(y0, ty(s.y[i])); y1 = std::max(y1, ty(s.y[i]));
    }
  if (!(x1 > x0)) { x0 -= 0.5; x1 += 0.5; }
  if (!(y1 > y0)) { y0 -= 0.5; y1 += 0.5; }
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad; y1 += pad;
  auto px = [&](double v) { return L + (tx(v) - x0) / (x1 - x0) * (W - L - R); };
  auto py = [&](double v) { return H - B - (ty(v) - y0) / (y1 - y0) * (H - T - B); };
  cv.stroke_polyline({{L, T}, {L, H - B}, {W - R, H - B}}, {0, 0, 0}, 1.2);
  for (int k = 0; k <= 4; ++k) {
    const double fx = x0 + (x1 - x0) * k / 4, fy = y0 + (y1 - y0) * k / 4;
    const double vx = log_x ? std::pow(10, fx) : fx, vy = log_y ? std::pow(10, fy) : fy;
    const double sx = L + (W - L - R) * k / 4.0, sy = H - B - (H - T - B) * k / 4.0;
    cv.stroke_polyline({{sx, H - B}, {sx, H - B + 5}}, {0, 0, 0});
    cv.text(sx - 18, H - B + 18, tick_label(vx), 11);
    cv.stroke_polyline({{L - 5, sy}, {L, sy}}, {0, 0, 0});
    cv.text(8, sy + 4, tick_label(vy), 11);
  }
  cv.text(L + (W - L - R) / 2.0 - 4.0 * xlabel.size() / 2, H - 15, xlabel, 13);
  cv.text(8, T - 10, ylabel, 13);
  cv.text(L + 10, 20, title, 14);
  std::vector<std::vector<std::pair<double, double>>> pts(series.size());
  for (std::size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) pts[k].emplace_back(px(s.x[i]), py(s.y[i]));
    if (s.markers)
      for (const auto& p : pts[k]) cv.circle(p.first, p.second, 3, s.colour, 1.5);
    else
      cv.stroke_polyline(pts[k], s.colour, 2.0);
  }
  draw_legend(cv, series, pts, L + 6.0, T + 2.0, W - R - 4.0, H - B - 4.0);
  cv.save(path);
}

}  // namespace segflow
