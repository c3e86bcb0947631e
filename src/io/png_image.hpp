// PNG pictures drawn with cairo: a canvas for concentration fields (e.g. a drum cross-section)
// and a quick x-y line plot. Files are written under a temporary name and renamed into place.
#pragma once
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace segflow {

using Rgb = std::array<double, 3>;  // components in [0, 1]

// Blue (species 2, c = 0) - white - red (species 1, c = 1).
Rgb colour_map(double c);

class Canvas {
 public:
  Canvas(int width, int height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  // Pixel coordinates, origin top-left.
  void fill_polygon(const std::vector<std::pair<double, double>>& pts, Rgb c);
  void stroke_polyline(const std::vector<std::pair<double, double>>& pts, Rgb c, double width = 1.0, bool closed = false);
  void circle(double x, double y, double r, Rgb c, double width = 1.0);
  void text(double x, double y, const std::string& s, double size = 12.0, Rgb c = {0, 0, 0});
  double text_width(const std::string& s, double size = 12.0) const;  // advance of `s` in pixels
  // A vertical colour bar for colour_map with its end labels.
  void colour_bar(double x, double y, double w, double h, const std::string& low, const std::string& high);
  int width() const { return w_; }
  int height() const { return h_; }
  void save(const std::string& path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int w_, h_;
};

struct PlotSeries {
  std::vector<double> x, y;
  Rgb colour;
  std::string label;
  bool markers = false;
};
void save_line_plot(const std::string& path, const std::vector<PlotSeries>& series, const std::string& xlabel,
                    const std::string& ylabel, const std::string& title, bool log_x = false, bool log_y = false);

}  // namespace segflow
