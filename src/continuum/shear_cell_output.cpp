// Output of the shear cell (layout in README "HDF5 layout"): /mesh and /final in HDF5, and the
// concentration profile as a PNG. Registered as the shear cell's writer.
#include <cstdio>

#include "continuum/field_writer.hpp"
#include "continuum/shear_cell.hpp"
#include "io/hdf5_file.hpp"
#include "io/png_image.hpp"

namespace segflow {
namespace {

void write_fields(const ContinuumProblem& p, Hdf5File& out, double, const double* c) {
  const auto& S = dynamic_cast<const ShearCell&>(p);
  const std::size_t n = S.cells();
  const double dy = S.dy();
  const auto& fs = S.face_states();
  std::vector<double> yc(n), yf(n + 1), I(n + 1), gd(n + 1), P(n + 1);
  for (std::size_t i = 0; i < n; ++i) yc[i] = (static_cast<double>(i) + 0.5) * dy;
  for (std::size_t j = 0; j <= n; ++j) {
    yf[j] = static_cast<double>(j) * dy;
    I[j] = fs[j].inertia;
    gd[j] = fs[j].shear_rate;
    P[j] = fs[j].pressure;
  }
  out.write("/mesh/y", yc, "m", "cell centres");
  out.write("/mesh/y_faces", yf, "m", "cell faces");
  out.write("/final/c", std::vector<double>(c, c + n), "-", "volume fraction of species 1");
  out.write("/final/w_s_faces", S.w_faces(), "m/s", "segregation velocity at the faces (c = c0)");
  out.write("/final/D_faces", S.D_faces(), "m^2/s", "diffusivity at the faces (c = c0)");
  out.write("/final/inertia_faces", I, "-", "inertia number at the faces");
  out.write("/final/shear_rate_faces", gd, "1/s", "shear rate at the faces");
  out.write("/final/pressure_faces", P, "Pa", "pressure at the faces");
}

void write_pictures(const ContinuumProblem& p, const std::string& stem, double t, const double* c) {
  const auto& S = dynamic_cast<const ShearCell&>(p);
  PlotSeries profile{{}, {}, {0.8, 0.15, 0.15}, "c (species 1)"};
  for (std::size_t i = 0; i < S.cells(); ++i) {
    profile.x.push_back(c[i]);
    profile.y.push_back((static_cast<double>(i) + 0.5) * S.dy() / S.H());
  }
  char title[128];
  std::snprintf(title, sizeof title, "shear cell concentration at t = %.4g s", t);
  save_line_plot(stem + "_profile.png", {profile}, "c", "y / H", title);
}

const FieldWriterRegistry::Registration registration({"shear_cell", write_fields, write_pictures});

}  // namespace
}  // namespace segflow
