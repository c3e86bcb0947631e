// The baffled drum's kinematics against the DEM's phase averages (issue 13 §2, before any
// segregation): for every stored DEM run of validation/baffle, the continuum's layer built from
// that run's own RPM, fill, dynamic angle and layer shear rate, and its baffle (same length, same
// phase convention), against the DEM's measured layer thickness, surface speed, phase-mean baffle
// position and the phase bins in which the baffle is inside the layer.
// With SEGFLOW_BAFFLE_KINEMATICS_TABLE=PATH it also writes the comparison as a markdown table
// (validation/baffle/continuum/kinematics.sh regenerates validation/baffle/continuum/kinematics.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "continuum/baffle_kinematics.hpp"

using namespace segflow;

namespace {

constexpr double kR = 0.03, kD = 0.003;  // the DEM drum: R = 10 d, d = 3 mm
constexpr int kCells = 28;               // streamtubes (the kinematics do not depend on them beyond the cut's sampling)
const char* kRuns[] = {"density_rpm4", "density_rpm8", "density_rpm16", "density_rpm32",
                       "size_rpm8",    "size_rpm16",   "size_rpm32"};

nlohmann::json dem(const std::string& run) {
  std::ifstream f(std::string(SEGFLOW_SOURCE_DIR) + "/validation/baffle/" + run + ".json");
  EXPECT_TRUE(f.good()) << run;
  return nlohmann::json::parse(f);
}

double toml_number(const std::string& toml, const std::string& key) {
  std::smatch m;
  const std::regex re("\\n" + key + " = ([-0-9.eE+]+)");
  if (!std::regex_search(toml, m, re)) throw std::runtime_error("no " + key + " in the DEM case");
  return std::stod(m[1]);
}

struct Point {
  std::string run;
  double rpm = 0, fill = 0, theta_deg = 0, gdot = 0;
  double delta_dem = 0, delta_se = 0, u_dem = 0, u_se = 0;  // centre thickness (phase mean, SE over phases), surface speed
  double delta_model = 0, u_model = 0;
  double shape_rms = 0;                  // rms of (DEM - model) thickness / delta0 over the inner 80 % of the chord
  std::vector<int> cut_dem, cut_model;   // phase bins with the baffle inside the layer
  std::vector<double> depth_dem, depth_model, root_offset_mm;
  bool full_model = false;
};

Point compare(const std::string& run) {
  const nlohmann::json j = dem(run);
  const nlohmann::json& ph = j["phase"];
  Point p;
  p.run = run;
  p.rpm = toml_number(j["case_resolved_toml"].get<std::string>(), "rpm");
  p.fill = j["fill"];
  p.theta_deg = j["dynamic_angle"];
  p.gdot = j["layer_shear_rate"];
  const double omega = 2 * M_PI * p.rpm / 60.0;
  const DrumSection sec = DrumSection::from_fill(kR, p.fill);
  const double delta0 = sec.L * std::sqrt(omega / p.gdot);
  const StreamtubeGrid g(sec, delta0, omega, 2 * kCells, kCells);
  const BaffleKinematics kin(g, {0.5 * kR, 0.0, p.theta_deg * M_PI / 180.0, omega});
  // Centre thickness: mean and SE over the phase bins; the model's layer is not cut at the centre.
  const int P = ph["bins"];
  std::vector<double> th;
  for (int b = 0; b < P; ++b) th.push_back(ph["layer_thickness_centre"][b]);
  double m = 0, v = 0;
  for (double x : th) m += x / P;
  for (double x : th) v += (x - m) * (x - m) / (P - 1);
  p.delta_dem = m;
  p.delta_se = std::sqrt(v / P);
  p.delta_model = kin.flowing_depth(0.0, 0.0);
  // Surface speed: the DEM's is the mean speed of the top half-d bin at the centre (tumbler.cpp).
  p.u_dem = j["surface_speed"];
  p.u_model = p.gdot * (delta0 - 0.25 * kD);
  // Thickness profile shape, phase- and column-wise, where the DEM measured a base.
  const auto& xs = ph["profiles"]["xi"];
  double ss = 0;
  int n = 0;
  for (int b = 0; b < P; ++b)
    for (std::size_t c = 0; c < xs.size(); ++c) {
      const double x = xs[c], t = ph["profiles"]["layer_thickness"][b][c].is_number() ? ph["profiles"]["layer_thickness"][b][c].get<double>() : NAN;
      if (!std::isfinite(t) || std::abs(x) > 0.8 * sec.L) continue;
      const double beta = (2 * M_PI / P) * (b + 0.625);  // the bin's mean sample angle (below)
      const double e = (t - kin.flowing_depth(beta, x)) / delta0;
      ss += e * e;
      ++n;
    }
  p.shape_rms = std::sqrt(ss / n);
  // Phase bins: the DEM samples each bin at 1/4 .. 4/4 of its width (48 samples per revolution,
  // 12 bins); the model's phase-mean plate is the mean of its positions there.
  for (int b = 0; b < P; ++b) {
    BaffleKinematics::Point r{0, 0}, t{0, 0};
    for (int k = 1; k <= 4; ++k) {
      const double beta = (2 * M_PI / P) * (b + 0.25 * k);
      const auto rr = kin.root(beta), tt = kin.tip(beta);
      r.x += rr.x / 4;
      r.y += rr.y / 4;
      t.x += tt.x / 4;
      t.y += tt.y / 4;
      p.full_model |= kin.cut(beta).full;
    }
    const auto& btr = ph["baffle_tip_root"][b];
    p.root_offset_mm.push_back(1e3 * std::hypot(r.x - btr[2].get<double>(), r.y - btr[3].get<double>()));
    const BaffleCut c = kin.cut_of(r, t);
    const double dd = ph["cut"][b]["depth_fraction"];
    if (dd > 0) p.cut_dem.push_back(b);
    if (c.depth_fraction > 0) p.cut_model.push_back(b);
    p.depth_dem.push_back(dd);
    p.depth_model.push_back(c.depth_fraction);
  }
  return p;
}

std::string bins(const std::vector<int>& b) {
  std::ostringstream os;
  for (std::size_t k = 0; k < b.size(); ++k) os << (k ? " " : "") << b[k];
  return b.empty() ? "-" : os.str();
}

void write_table(const std::vector<Point>& pts, const std::string& path) {
  std::ofstream o(path);
  o << "| DEM run | RPM | fill | theta deg | gamma_dot 1/s | delta centre DEM mm (SE) | delta0 model mm | diff / SE | "
       "u_surf DEM m/s | u_surf model m/s | rel. diff | thickness rms / delta0 | cut bins DEM | cut bins model | "
       "depth fraction DEM / model in the DEM's cut bins | root offset mm (max) |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : pts) {
    std::ostringstream depth;
    for (int b : p.cut_dem) depth << (depth.tellp() > 0 ? "; " : "") << b << ": " << p.depth_dem[b] << " / " << p.depth_model[b];
    o.precision(3);
    o << "| " << p.run << " | " << p.rpm << " | " << p.fill << " | " << p.theta_deg << " | " << p.gdot << " | "
      << 1e3 * p.delta_dem << " (" << 1e3 * p.delta_se << ") | " << 1e3 * p.delta_model << " | "
      << (p.delta_model - p.delta_dem) / p.delta_se << " | " << p.u_dem << " | " << p.u_model << " | "
      << (p.u_model - p.u_dem) / p.u_dem << " | " << p.shape_rms << " | " << bins(p.cut_dem) << " | " << bins(p.cut_model)
      << " | " << depth.str() << " | " << *std::max_element(p.root_offset_mm.begin(), p.root_offset_mm.end()) << " |\n";
  }
}

}  // namespace

TEST(BaffleDemKinematics, LayerSurfaceSpeedAndCutAgainstTheDem) {
  std::vector<Point> pts;
  for (const char* r : kRuns) pts.push_back(compare(r));
  if (const char* path = std::getenv("SEGFLOW_BAFFLE_KINEMATICS_TABLE")) write_table(pts, path);
  for (const auto& p : pts) {
    SCOPED_TRACE(p.run);
    std::printf("%s: delta DEM %.2f (SE %.2f) model %.2f mm; u DEM %.3f model %.3f; shape rms %.3f; cut DEM %s model %s\n",
                p.run.c_str(), 1e3 * p.delta_dem, 1e3 * p.delta_se, 1e3 * p.delta_model, p.u_dem, p.u_model, p.shape_rms,
                bins(p.cut_dem).c_str(), bins(p.cut_model).c_str());
    // Tolerance: the thin-layer model's own neglected order, delta0/L (0.26-0.37 at these
    // points; the DEM layer is a third of the radius deep). Measured: within -23 .. +24 %.
    const double order = p.delta_model / DrumSection::from_fill(kR, p.fill).L;
    EXPECT_LE(std::abs(p.delta_model - p.delta_dem) / p.delta_dem, order);
    EXPECT_LE(std::abs(p.u_model - p.u_dem) / p.u_dem, order);
    EXPECT_LE(p.shape_rms, order);  // thickness profile over the inner 80 % of the chord, every phase
    // The plate is where the DEM's phase-mean baffle is, to within one bin's arc at the wall.
    EXPECT_LT(*std::max_element(p.root_offset_mm.begin(), p.root_offset_mm.end()), 1e3 * kR * 2 * M_PI / 12);
    // Every bin in which the DEM finds the baffle inside its layer, the model does too, to within
    // one bin (the reverse is not asserted: the DEM's cuts are lower bounds, validation/baffle/NOTES.md).
    for (int b : p.cut_dem) {
      bool near = false;
      for (int m : p.cut_model) near |= std::min((b - m + 12) % 12, (m - b + 12) % 12) <= 1;
      EXPECT_TRUE(near) << "DEM cut bin " << b << " has no model cut within one bin";
    }
  }
}
