// The filled cross-section of a rotating drum and the IS boxes on it (src/physics.md §2.2, §5).
// The continuum tumbler and the DEM tumbler measure the intensity of segregation (Eq. 3-20) on
// exactly these boxes, so both build them with this code.
//
// Frame ("surface frame"): origin at the midpoint of the free-surface chord, x along the chord
// pointing downstream (the direction the surface layer flows), y normal to the chord pointing
// up, out of the material. The drum axis is at (0, h), h = R cos(Theta/2); Theta is the central
// angle of the chord, f = (Theta - sin Theta)/(2 pi). The filled region is
//     F = { (x, y) : y <= 0 and x^2 + (y - h)^2 <= R^2 }.
// In the laboratory the frame is rotated so that the chord makes the dynamic angle theta with
// the horizontal (downstream goes down); a DEM maps particle centres into this frame with its
// own measured surface angle and drum centre.
//
// Boxes: the square grid of side a with one grid line on the chord (y = 0) and one on the
// normal through the chord midpoint (x = 0): square (p, q) = [p a, (p+1) a) x [-(q+1) a, -q a),
// p integer, q >= 0. Each square is clipped to F (exact area, no sampling). A clipped piece
// whose area is at least a^2/2 is a box of its own; a smaller non-empty piece joins the box
// whose square centre is nearest to its own square centre (ties: smaller q, then smaller p).
// Boxes are numbered by (q, p) ascending, i.e. row by row from the surface down, upstream to
// downstream. Every point of F lies in exactly one box, so the boxes cover the whole filled
// cross-section, bed and core included; their areas lie between a^2/2 and a few a^2 (only at
// the rim) and are a^2 in the interior.
#pragma once
#include <cstddef>
#include <vector>

namespace segflow {

struct DrumSection {
  double R = 0.0;      // m, drum radius
  double fill = 0.0;   // -, area fraction of the cross-section
  double Theta = 0.0;  // rad, central angle of the free-surface chord
  double L = 0.0;      // m, half chord length R sin(Theta/2)
  double h = 0.0;      // m, signed distance from the chord to the axis, R cos(Theta/2) (> 0: axis above the material)

  // Solves f = (Theta - sin Theta)/(2 pi) for Theta (monotone in Theta, bisection to round-off).
  static DrumSection from_fill(double R, double fill);
  bool contains(double x, double y) const { return y <= 0.0 && x * x + (y - h) * (y - h) <= R * R; }
  double area() const;  // m^2, exact: R^2 (Theta - sin Theta) / 2
  // Exact area of F within the rectangle [x0, x1] x [y0, y1].
  double area_in_rectangle(double x0, double x1, double y0, double y1) const;
};

struct TumblerBox {
  double area = 0.0;     // m^2, exact area of the box (its clipped squares)
  double cx = 0.0, cy = 0.0;  // m, centre of its own square (the one with the largest piece)
  std::vector<std::pair<int, int>> squares;  // (p, q) of the grid squares it is made of
};

class TumblerBoxGrid {
 public:
  TumblerBoxGrid(const DrumSection& s, double box_size);
  std::size_t size() const { return boxes_.size(); }
  const std::vector<TumblerBox>& boxes() const { return boxes_; }
  double box_size() const { return a_; }
  const DrumSection& section() const { return s_; }
  // Box index of a point in the surface frame, or -1 when the point is outside F.
  int box_of(double x, double y) const;
  // Box index of grid square (p, q), or -1 when the square does not meet F.
  int box_of_square(int p, int q) const;
  int p_min() const { return p0_; }
  int p_max() const { return p0_ + np_ - 1; }
  int q_max() const { return nq_ - 1; }

 private:
  DrumSection s_;
  double a_;
  int p0_ = 0, np_ = 0, nq_ = 0;
  std::vector<int> square_box_;  // (q * np + (p - p0)) -> box
  std::vector<TumblerBox> boxes_;
};

}  // namespace segflow
