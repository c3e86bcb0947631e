// Output of the tumbler (layout in README "HDF5 layout"): the layer on its streamtube mesh, the
// bed on a polar band mesh, the core, the IS boxes and the geometry as HDF5 + an XDMF sidecar,
// and a PNG of the concentration in the laboratory frame. Registered as the tumbler's writer.
#include <cmath>
#include <filesystem>
#include <limits>

#include "continuum/field_writer.hpp"
#include "continuum/regime_checks.hpp"
#include "continuum/tumbler.hpp"
#include "io/hdf5_file.hpp"
#include "io/png_image.hpp"
#include "io/xdmf_writer.hpp"
#include "measure/intensity.hpp"

namespace segflow {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The streamtube grid as a structured (M + 1) x (nx + 1) node mesh, rows = streamlines
// s_M (bottom) .. s_0 (surface), clamped to the layer bottom: cells of tubes absent from a column
// collapse onto the bottom with zero area and carry NaN.
XdmfCurvilinearGrid write_layer(const TumblerProblem& T, Hdf5File& out, const double* c) {
  const StreamtubeGrid& g = T.grid();
  const std::size_t nx = g.cells_along(), ny = g.cells_across(), rows = ny + 1, cols = nx + 1;
  const auto& xi_f = g.xi_faces();
  std::vector<double> X(rows * cols), Y(rows * cols), C(ny * nx, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t r = 0; r <= ny; ++r)
    for (std::size_t i = 0; i <= nx; ++i) {
      X[r * cols + i] = g.section().L * xi_f[i];
      Y[r * cols + i] = g.streamline_y(xi_f[i], ny - r);
    }
  for (std::size_t i = 0; i < nx; ++i)
    for (std::size_t j = 0; j < g.cells_per_column()[i]; ++j) C[(ny - 1 - g.tube(i, j)) * nx + i] = c[g.cell(i, j)];
  std::vector<double> cells_per_column(g.cells_per_column().begin(), g.cells_per_column().end());
  out.write("/layer/xi_faces", xi_f, "-", "xi = x/L of the column faces");
  out.write("/layer/streamlines_s", g.streamlines_s(), "-",
            "s_t of the streamlines bounding the tubes, s = (1 - xi^2) - ((y + delta)/delta0)^2 (0 at the surface)");
  out.write("/layer/cells_per_column", cells_per_column, "-", "streamtube cells in each column (the lowest is cut by the layer bottom)");
  out.write("/layer/x_nodes", X, rows, cols, "m", "x of the layer grid nodes (surface frame), rows = streamlines from the bottom, cols = xi");
  out.write("/layer/y_nodes", Y, rows, cols, "m", "y of the layer grid nodes (surface frame), clamped to the layer bottom");
  out.write("/layer/c", C, ny, nx, "-",
            "volume fraction of species 1 in the layer cells (rows = tubes from the deepest, cols = columns; NaN: tube absent)");
  out.write("/layer/c_cells", std::vector<double>(c, c + g.cells()), "-", "the layer state in solver order (column by column, bottom up)");
  out.write("/layer/cell_area", g.cell_measure(), "m", "exact cell area per unit L");
  const auto& fs = T.face_states();
  std::vector<double> I(fs.size()), P(fs.size());
  for (std::size_t f = 0; f < fs.size(); ++f) {
    I[f] = fs[f].inertia;
    P[f] = fs[f].pressure;
  }
  out.write("/layer/w_s_faces", T.w_faces(), "m/s",
            "segregation velocity at c = c0 on the faces across the layer, column by column from the bottom (0 at surface and bottom)");
  out.write("/layer/inertia_faces", I, "-", "inertia number on the same faces");
  out.write("/layer/pressure_faces", P, "Pa", "lithostatic pressure on the same faces");
  return {"layer", "/layer/x_nodes", "/layer/y_nodes", rows, cols, {{"c", "/layer/c"}}};
}

// Bed: band means, transit times, the outflow history and the field on a polar band mesh.
XdmfCurvilinearGrid write_bed(const TumblerProblem& T, Hdf5File& out, double t, const double* c) {
  const StreamtubeGrid& g = T.grid();
  const std::size_t nb = g.bands(), na = 64;
  const auto& r_face = g.band_edge_radius();
  const auto& phi_face = g.band_edge_angle();
  const auto& tau = g.band_transit();
  out.write("/bed/mean_concentration", std::vector<double>(c + g.cells(), c + g.cells() + nb), "-",
            "mean concentration of the material in transit in each bed band");
  out.write("/bed/transit_time", tau, "s", "arc time from outflow at xi to inflow at -xi (2 phi / omega)");
  out.write("/bed/band_face_radius", r_face, "m", "distance from the drum axis to the layer bottom at the band edges");
  out.write("/bed/outflow_flux", g.band_flux(), "m/s", "psi flux through each outflow bottom face (per unit L)");
  out.write("/bed/history_t", T.bed().history_t(), "s", "accepted step times of the outflow history");
  out.write("/bed/history_c", T.bed().history_c(), T.bed().history_t().size(), nb, "-",
            "outflow concentration of each band at those times");
  std::vector<double> BX((nb + 1) * (na + 1)), BY((nb + 1) * (na + 1)), BC(nb * na);
  for (std::size_t k = 0; k <= nb; ++k)
    for (std::size_t m = 0; m <= na; ++m) {
      const double beta = phi_face[k] * (1.0 - 2.0 * static_cast<double>(m) / static_cast<double>(na));
      BX[k * (na + 1) + m] = r_face[k] * std::sin(beta);
      BY[k * (na + 1) + m] = g.section().h - r_face[k] * std::cos(beta);
    }
  for (std::size_t k = 0; k < nb; ++k)
    for (std::size_t m = 0; m < na; ++m)
      BC[k * na + m] = T.bed_at(k, (static_cast<double>(m) + 0.5) / static_cast<double>(na) * tau[k], t, c);
  out.write("/bed/x_nodes", BX, nb + 1, na + 1, "m", "x of the bed band mesh nodes (rows = band edges, cols = arc)");
  out.write("/bed/y_nodes", BY, nb + 1, na + 1, "m", "y of the bed band mesh nodes");
  out.write("/bed/c", BC, nb, na, "-", "volume fraction of species 1 in the bed (band x arc fraction)");
  return {"bed", "/bed/x_nodes", "/bed/y_nodes", nb + 1, na + 1, {{"c", "/bed/c"}}};
}

// The never-visited core (fill > 1/2) on a polar mesh.
XdmfCurvilinearGrid write_core(const TumblerProblem& T, Hdf5File& out, double t) {
  const double rc = T.core_radius(), h = T.section().h;
  const std::size_t nr = 16, nt = 64;
  std::vector<double> KX((nr + 1) * (nt + 1)), KY((nr + 1) * (nt + 1)), KC(nr * nt);
  for (std::size_t a = 0; a <= nr; ++a)
    for (std::size_t b = 0; b <= nt; ++b) {
      const double r = rc * static_cast<double>(a) / nr, be = 2.0 * M_PI * static_cast<double>(b) / nt;
      KX[a * (nt + 1) + b] = r * std::sin(be);
      KY[a * (nt + 1) + b] = h - r * std::cos(be);
    }
  for (std::size_t a = 0; a < nr; ++a)
    for (std::size_t b = 0; b < nt; ++b) {
      const double r = rc * (a + 0.5) / nr, be = 2.0 * M_PI * (b + 0.5) / nt;
      KC[a * nt + b] = T.initial().core_at(r * std::sin(be), h - r * std::cos(be), t);
    }
  out.write("/core/x_nodes", KX, nr + 1, nt + 1, "m", "x of the core mesh nodes (never-visited core, fill > 1/2)");
  out.write("/core/y_nodes", KY, nr + 1, nt + 1, "m", "y of the core mesh nodes");
  out.write("/core/c", KC, nr, nt, "-", "volume fraction of species 1 in the core (initial state, rotated)");
  return {"core", "/core/x_nodes", "/core/y_nodes", nr + 1, nt + 1, {{"c", "/core/c"}}};
}

// IS boxes (measure/tumbler_boxes.hpp): one row per box.
void write_boxes(const TumblerBoxGrid& grid, Hdf5File& out) {
  const auto& bx = grid.boxes();
  std::vector<double> area, cx, cy, nsq;
  std::vector<long> squares;
  for (std::size_t b = 0; b < bx.size(); ++b) {
    area.push_back(bx[b].area);
    cx.push_back(bx[b].cx);
    cy.push_back(bx[b].cy);
    nsq.push_back(static_cast<double>(bx[b].squares.size()));
    for (const auto& [p, q] : bx[b].squares) {
      squares.push_back(static_cast<long>(b));
      squares.push_back(p);
      squares.push_back(q);
    }
  }
  out.write("/boxes/area", area, "m^2", "exact area of each IS box");
  out.write("/boxes/centre_x", cx, "m", "x of the centre of the box's own grid square (surface frame)");
  out.write("/boxes/centre_y", cy, "m", "y of the centre of the box's own grid square (surface frame)");
  out.write("/boxes/square_count", nsq, "-", "grid squares making up each box (1, or more where rim slivers joined)");
  out.write_ints("/boxes/squares", squares, "flattened (box, p, q) triples: square [p a, (p+1) a) x [-(q+1) a, -q a)");
  out.attr("/boxes", "box_size_m", grid.box_size());
  out.attr("/boxes", "construction",
           std::string("square grid of side a anchored at the chord midpoint (lines x = 0, y = 0), clipped to the fill; "
                       "pieces >= a^2/2 are boxes, smaller pieces join the box with the nearest square centre"));
}

void write_geometry(const TumblerProblem& T, Hdf5File& out) {
  const TumblerSettings& s = T.settings();
  out.attr("/geometry", "R_m", s.sec.R);
  out.attr("/geometry", "fill", s.sec.fill);
  out.attr("/geometry", "Theta_rad", s.sec.Theta);
  out.attr("/geometry", "half_chord_m", s.sec.L);
  out.attr("/geometry", "axis_above_surface_m", s.sec.h);
  out.attr("/geometry", "delta0_m", s.delta0);
  out.attr("/geometry", "shear_rate_1_per_s", s.shear_rate);
  out.attr("/geometry", "omega_rad_per_s", s.omega);
  out.attr("/geometry", "dynamic_angle_deg", s.theta / kDeg);
  out.attr("/geometry", "static_angle_deg", s.theta_s / kDeg);
  out.attr("/geometry", "frame",
           std::string("surface frame: origin at the chord midpoint, x downstream along the surface, y up; axis at (0, h)"));
}

void write_fields(const ContinuumProblem& p, Hdf5File& out, double t, const double* c) {
  const auto& T = dynamic_cast<const TumblerProblem&>(p);
  std::vector<XdmfCurvilinearGrid> grids{write_layer(T, out, c), write_bed(T, out, t, c)};
  if (T.core_radius() > 0.0) grids.push_back(write_core(T, out, t));
  write_boxes(T.boxes(), out);
  write_geometry(T, out);
  write_xdmf(xdmf_path_for(out.path()), std::filesystem::path(out.path()).filename().string(), grids, t);
}

// Pictures: surface frame -> laboratory (downstream goes down-right at the dynamic angle) ->
// pixels, with the drum axis at the centre.
struct LabView {
  double scale, cxp = 320.0, cyp = 330.0, ct, st, h;
  LabView(const TumblerProblem& T)
      : scale(280.0 / T.section().R), ct(std::cos(T.settings().theta)), st(std::sin(T.settings().theta)), h(T.section().h) {}
  std::pair<double, double> px(double x, double y) const {
    const double X = x * ct + (y - h) * st, Y = -x * st + (y - h) * ct;
    return {cxp + scale * X, cyp - scale * Y};
  }
  std::pair<double, double> at_angle(double r, double beta) const { return {r * std::sin(beta), h - r * std::cos(beta)}; }
};

// Bed bands: quads between the band-edge circles, from the exit (beta = +phi) to re-entry.
void paint_bed(const TumblerProblem& T, const LabView& v, Canvas& cv, double t, const double* c) {
  const StreamtubeGrid& g = T.grid();
  const auto& r_face = g.band_edge_radius();
  const auto& phi_face = g.band_edge_angle();
  const int na = 96;
  for (std::size_t k = 0; k < g.bands(); ++k)
    for (int m = 0; m < na; ++m) {
      const double u0 = static_cast<double>(m) / na, u1 = static_cast<double>(m + 1) / na;
      std::vector<std::pair<double, double>> poly;
      for (double u : {u0, u1}) {
        const auto [x, y] = v.at_angle(r_face[k], phi_face[k] * (1 - 2 * u));
        poly.push_back(v.px(x, y));
      }
      for (double u : {u1, u0}) {
        const auto [x, y] = v.at_angle(r_face[k + 1], phi_face[k + 1] * (1 - 2 * u));
        poly.push_back(v.px(x, y));
      }
      cv.fill_polygon(poly, colour_map(T.bed_at(k, 0.5 * (u0 + u1) * g.band_transit()[k], t, c)));
    }
}

void paint_core(const TumblerProblem& T, const LabView& v, Canvas& cv, double t) {
  const double rc = T.core_radius();
  const int nr = 24, nt = 96;
  for (int a = 0; a < nr; ++a)
    for (int b = 0; b < nt; ++b) {
      const double r0 = rc * a / nr, r1 = rc * (a + 1) / nr;
      const double b0 = 2 * M_PI * b / nt, b1 = 2 * M_PI * (b + 1) / nt;
      std::vector<std::pair<double, double>> poly;
      for (auto [r, be] : {std::pair{r0, b0}, std::pair{r1, b0}, std::pair{r1, b1}, std::pair{r0, b1}}) {
        const auto [x, y] = v.at_angle(r, be);
        poly.push_back(v.px(x, y));
      }
      const auto [xm, ym] = v.at_angle(0.5 * (r0 + r1), 0.5 * (b0 + b1));
      cv.fill_polygon(poly, colour_map(T.initial().core_at(xm, ym, t)));
    }
}

void paint_layer(const TumblerProblem& T, const LabView& v, Canvas& cv, const double* c) {
  const StreamtubeGrid& g = T.grid();
  const double L = g.section().L;
  for (std::size_t i = 0; i < g.cells_along(); ++i)
    for (std::size_t j = 0; j < g.cells_per_column()[i]; ++j) {
      std::vector<std::pair<double, double>> poly;
      const int sub = 4;  // follow the curved cell sides
      const std::size_t t_top = g.tube(i, j), t_bot = t_top + 1;
      for (int s = 0; s <= sub; ++s) {
        const double xi = g.xi_faces()[i] + g.xi_widths()[i] * s / sub;
        poly.push_back(v.px(L * xi, g.streamline_y(xi, t_bot)));
      }
      for (int s = sub; s >= 0; --s) {
        const double xi = g.xi_faces()[i] + g.xi_widths()[i] * s / sub;
        poly.push_back(v.px(L * xi, g.streamline_y(xi, t_top)));
      }
      cv.fill_polygon(poly, colour_map(c[g.cell(i, j)]));
    }
}

// Mask outside the drum (a low-fill layer can poke through the wall), then the outlines.
void paint_outlines(const TumblerProblem& T, const LabView& v, Canvas& cv, int W, int H) {
  const double R = T.section().R, L = T.section().L;
  std::vector<std::pair<double, double>> mask{{0, 0}, {W, 0}, {W, H}, {0, H}, {0, 0}};
  const int n = 360;
  for (int m = 0; m <= n; ++m) {
    const double a = -2 * M_PI * m / n;
    mask.push_back({v.cxp + (v.scale * R + 1) * std::cos(a), v.cyp + (v.scale * R + 1) * std::sin(a)});
  }
  cv.fill_polygon(mask, {1, 1, 1});
  cv.circle(v.cxp, v.cyp, v.scale * R, {0.2, 0.2, 0.2}, 2.0);
  cv.stroke_polyline({v.px(-L, 0.0), v.px(L, 0.0)}, {0.2, 0.2, 0.2}, 1.0);
  std::vector<std::pair<double, double>> bottom;
  for (int m = 0; m <= 100; ++m) {
    const double xi = -1.0 + 2.0 * m / 100;
    bottom.push_back(v.px(L * xi, -T.grid().delta(xi)));
  }
  cv.stroke_polyline(bottom, {0.35, 0.35, 0.35}, 0.8);
}

void write_pictures(const ContinuumProblem& p, const std::string& stem, double t, const double* c) {
  const auto& T = dynamic_cast<const TumblerProblem&>(p);
  const int W = 720, H = 640;
  Canvas cv(W, H);
  const LabView v(T);
  paint_bed(T, v, cv, t, c);
  if (T.core_radius() > 0.0) paint_core(T, v, cv, t);
  paint_layer(T, v, cv, c);
  paint_outlines(T, v, cv, W, H);
  const auto C = T.box_concentrations(t, c);
  const double IS = intensity_of_segregation(C).IS;
  const TumblerSettings& s = T.settings();
  cv.text(20, 28, "tumbler: concentration of species 1 (" + T.mixture().s1.name + ") at t = " + fmt_sig(t, 4) + " s", 15);
  cv.text(20, 50, "D = " + fmt_sig(2 * s.sec.R) + " m, fill " + fmt_sig(s.sec.fill) + ", " + fmt_sig(s.omega * 60 / (2 * M_PI)) +
                      " RPM, theta = " + fmt_sig(s.theta / kDeg) + " deg; IS = " + fmt_sig(IS, 4) + " on " +
                      std::to_string(C.size()) + " boxes of " + fmt_sig(s.boxes->box_size() * 100) + " cm",
          12);
  cv.colour_bar(W - 120, 120, 22, 400, "0 (" + T.mixture().s2.name + ")", "1 (" + T.mixture().s1.name + ")");
  cv.save(stem + "_concentration.png");
}

const FieldWriterRegistry::Registration registration({"tumbler", write_fields, write_pictures});
// The baffled drum (baffled_tumbler.hpp) is a tumbler: the same fields and pictures.
const FieldWriterRegistry::Registration baffled({"tumbler_baffle", write_fields, write_pictures});

}  // namespace
}  // namespace segflow
