// The baffled drum's layer-storage model (continuum/baffle_layer_storage.hpp, validation/baffle/
// STORAGE.md): without a baffle its discrete steady state is the thin layer's, exactly; the cells'
// rates sum to zero at any state and time, so the layer volume is conserved to round-off through
// full cuts (which the test checks do occur); a wall stores exactly the bed's supply upstream of
// it; bad input is refused; the case key runs it and reports it. Session 9: the DEM's own surface-angle
// measure applied to the model reads a plane as its angle and counts the plate's solid out; the plate's
// load keeps layer + load exact and spills over a period all it lifts; without an upstream wall it is
// the session-8 model number for number.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "continuum/baffle_layer_storage.hpp"
#include "../cli_run.hpp"

using namespace segflow;
namespace fs = std::filesystem;

namespace {

constexpr double kDeg = M_PI / 180.0;

// The DEM size drum at 16 RPM (validation/baffle/size075long_rpm16.json: fill 0.345, 31.7 deg,
// gamma_dot 20.9 1/s), where the R/2 plate walls the layer for part of the revolution.
LayerStorageSpec size_drum(double length_over_R) {
  LayerStorageSpec s;
  s.sec = DrumSection::from_fill(0.03, 0.345);
  s.theta = 31.7 * kDeg;
  s.theta_s = 24.0 * kDeg;
  s.omega = 16.0 * 2.0 * M_PI / 60.0;
  s.shear_rate = 20.9;
  s.baffle = {length_over_R * s.sec.R, 0.0, s.theta, s.omega};
  s.cells = 40;
  return s;
}

}  // namespace

// No baffle: the discrete steady state is d_ss, its face fluxes are omega (L^2 - x^2)/2 and its
// rates vanish, to round-off; one period changes nothing.
TEST(LayerStorage, SteadyThinLayerWithoutBaffle) {
  const LayerStorageModel m(size_drum(0.0));
  const double L = size_drum(0.0).sec.L, w = size_drum(0.0).omega;
  std::vector<double> q, r;
  m.fluxes(0.0, m.steady_depth(), q);
  m.rates(0.0, m.steady_depth(), r);
  for (std::size_t k = 0; k < q.size(); ++k) {
    const double x = m.x_faces()[k], exact = 0.5 * w * (L * L - x * x);
    EXPECT_NEAR(q[k], exact, 1e-13 * w * L * L) << k;
  }
  for (double v : r) EXPECT_LT(std::abs(v), 1e-12 * w * L);
  const LayerStorageResult res = m.run_periodic({1e-10, 2, 12});
  EXPECT_TRUE(res.converged);
  EXPECT_EQ(res.periods, 1);
  EXPECT_DOUBLE_EQ(res.full_cut_fraction, 0.0);
  for (double f : res.mid_flux_ratio) EXPECT_NEAR(f, 1.0, 1e-9);
}

// At any state and time the cells' rates times their widths sum to zero (the face fluxes
// telescope and the exchanges integrate -omega x over [-L, L]); at a full cut the walled face
// carries nothing and the cells upstream of it gain exactly the bed's supply omega (L^2 - x_f^2)/2.
TEST(LayerStorage, RatesConserveVolumeAndAWallStoresTheSupply) {
  const LayerStorageSpec spec = size_drum(0.5);
  const LayerStorageModel m(spec);
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-0.3, 0.6);
  std::vector<double> q, r;
  int walls = 0;
  for (int n = 0; n < 720; ++n) {
    const double t = (n + 0.5) / 720.0 * 2.0 * M_PI / spec.omega;
    std::vector<double> d = m.steady_depth();
    for (double& v : d) v += u(gen) * m.delta0();
    m.fluxes(t, d, q);
    m.rates(t, d, r);
    double sum = 0.0, mag = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double dx = m.x_faces()[i + 1] - m.x_faces()[i];
      sum += r[i] * dx;
      mag += std::abs(r[i] * dx);
    }
    EXPECT_LT(std::abs(sum), 1e-14 * mag) << t;
    const StorageObstruction o = m.obstruction(t, m.steady_depth());
    if (!o.full) continue;
    ++walls;
    m.fluxes(t, m.steady_depth(), q);
    m.rates(t, m.steady_depth(), r);
    EXPECT_EQ(q[o.face], 0.0);
    double up = 0.0;
    for (std::size_t i = 0; i < o.face; ++i) up += r[i] * (m.x_faces()[i + 1] - m.x_faces()[i]);
    const double xf = m.x_faces()[o.face], L = spec.sec.L;
    EXPECT_NEAR(up, 0.5 * spec.omega * (L * L - xf * xf), 1e-12 * spec.omega * L * L) << t;
  }
  EXPECT_GT(walls, 10);  // the R/2 plate does wall the layer in this drum
}

// Through the periodic run, full cuts included, the layer volume stays at its initial value to
// round-off, and the run reaches a state that repeats.
TEST(LayerStorage, VolumeExactThroughFullCutsAndPeriodic) {
  const LayerStorageModel m(size_drum(0.5));
  const LayerStorageResult res = m.run_periodic({1e-6, 40, 12});
  EXPECT_GT(res.full_cut_fraction, 0.02);
  EXPECT_LT(res.mass_error_max, 1e-12);
  EXPECT_TRUE(res.converged) << res.change_per_period.back();
  EXPECT_GT(res.steps, 1000);
  // The wall holds back what the bed supplies: the flux over the middle of the chord is not constant.
  const auto [lo, hi] = std::minmax_element(res.mid_flux_ratio.begin(), res.mid_flux_ratio.end());
  EXPECT_LT(*lo, 0.95);
  EXPECT_GT(*hi, 1.05);
}

TEST(LayerStorage, BadInputThrows) {
  LayerStorageSpec s = size_drum(0.5);
  s.cells = 4;
  EXPECT_THROW(LayerStorageModel{s}, std::invalid_argument);
  s = size_drum(0.5);
  s.theta_s = s.theta;
  EXPECT_THROW(LayerStorageModel{s}, std::invalid_argument);
  s = size_drum(1.5);
  EXPECT_THROW(LayerStorageModel{s}, std::invalid_argument);
}

// The case key runs it from `segflow`, and a static angle above the dynamic one is refused (exit 2,
// the key named, no output).
TEST(LayerStorage, CaseKeyRunsItAndChecksTheStaticAngle) {
  const fs::path dir = fs::temp_directory_path() / ("segflow_storage_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string c = "--case tumbler_baffle --quiet --json --no-plots --set numerics.cells_across=6 "
                        "--set numerics.t_end=3.75 --set output.layer_storage=true --out '" + (dir / "o.h5").string() + "' ";
  const test::CliResult bad = test::run_segflow(c + "--set flow.static_angle=35", dir);
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("flow.static_angle"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "o.h5"));
  const test::CliResult ok = test::run_segflow(c, test::Stderr::dropped);
  ASSERT_EQ(ok.status, 0) << ok.output;
  const auto j = nlohmann::json::parse(ok.output);
  const auto& s = j.at("periodic").at("layer_storage");
  EXPECT_LT(s.at("volume_error_max_relative").get<double>(), 1e-12);
  EXPECT_EQ(s.at("phase").at("depth_m").size(), 12u);
  EXPECT_TRUE(s.at("converged").get<bool>());
  fs::remove_all(dir);
}

// The DEM scene's surface angle (measured_angle) reads a tilted flat surface s = eps x as the chord's
// angle less atan(eps) (a line stays a line under the frame's rotation, and the column fit is exact on
// it); a plate of no thickness carrying nothing leaves it there whatever its position.
TEST(LayerStorage, MeasuredAngleOfALineIsItsAngle) {
  LayerStorageSpec spec = size_drum(0.5);
  spec.column_width = 0.003;
  const LayerStorageModel m(spec);
  for (double eps : {0.0, 0.05, -0.08}) {
    std::vector<double> d = m.steady_depth();
    for (std::size_t i = 0; i < d.size(); ++i) d[i] += eps * m.x_centres()[i];
    const double want = (spec.theta - std::atan(eps)) / kDeg;
    for (double t : {0.0, 0.7, 1.9, 3.1}) EXPECT_NEAR(m.measured_angle(t, d, 0.0), want, 1e-9) << eps << " " << t;
  }
}

// The plate's solid is not particle volume: at the bottom (angle 0) it stands vertical in the laboratory,
// wholly in the column about X = 0; with an odd number of columns that column is the window's centre, so
// the fitted slope is unchanged; anywhere in the upstream half of the window (X > 0, where the surface is
// high) it takes volume off the high side and the measured surface is less steep.
TEST(LayerStorage, MeasuredAngleCountsThePlateSolidOut) {
  LayerStorageSpec spec = size_drum(0.5);
  spec.plate_thickness = 0.003;
  spec.column_width = 1.2 * spec.sec.L / 7.5;  // 7 columns
  const LayerStorageModel m(spec);
  const double T = 2.0 * M_PI / spec.omega;
  EXPECT_NEAR(m.measured_angle(0.0, m.steady_depth(), 0.0), spec.theta / kDeg, 1e-9);
  // Angle 30 deg: the plate leans from the bottom towards the upstream wall (laboratory X > 0), below the surface.
  const PlatePoint tip = baffle_point(spec.sec, spec.baffle, baffle_angle(spec.baffle, T / 12.0), spec.sec.R - spec.baffle.length);
  const double X = spec.sec.h * std::sin(spec.theta) - tip.x * std::cos(spec.theta) - tip.y * std::sin(spec.theta);
  ASSERT_GT(X, 0.0);
  ASSERT_LT(tip.y, 0.0);
  EXPECT_LT(m.measured_angle(T / 12.0, m.steady_depth(), 0.0), spec.theta / kDeg - 1.0);
}

// The plate's load: over the last period of the size drum's periodic state the plate lifts volume out
// of the layer at the upstream end and spills all of it back (the two equal to round-off, nothing left
// at the period's end), never more than its capacity, and the layer volume plus the load is exact.
TEST(LayerStorage, PlateLoadVolumeIsExactOverAPeriod) {
  LayerStorageSpec spec = size_drum(0.5);
  spec.plate_thickness = 0.003;
  spec.plate_load = true;
  const LayerStorageModel m(spec);
  const LayerStorageResult res = m.run_periodic({1e-3, 40, 12});
  EXPECT_TRUE(res.converged);
  EXPECT_LT(res.mass_error_max, 1e-12);
  EXPECT_GT(res.load_captured, 1e-3 * m.delta0() * spec.sec.L);  // it does carry something
  EXPECT_NEAR(res.load_released, res.load_captured, 1e-12 * res.load_captured);
  EXPECT_EQ(res.load_end, 0.0);
  const double l = spec.baffle.length;
  EXPECT_LE(res.load_max, 0.5 * l * l + 1e-18);
  double cap = 0.0;
  for (int k = 0; k < 720; ++k) cap = std::max(cap, m.plate_capacity(k / 720.0 * 2.0 * M_PI / spec.omega));
  EXPECT_LE(res.load_max, cap * (1.0 + 1e-12));
}

// The limit where it is the session-8 model: in the half-full drum the plate never walls the layer at
// the upstream end, so it never takes a load and the run is the same, number for number, with it on or off.
TEST(LayerStorage, PlateLoadReducesToTheOldModelWithoutAnUpstreamWall) {
  LayerStorageSpec spec = size_drum(0.5);
  spec.sec = DrumSection::from_fill(0.03, 0.512);
  spec.theta = 29.9 * kDeg;
  spec.shear_rate = 17.0;
  spec.baffle.theta = spec.theta;
  spec.plate_thickness = 0.003;
  const LayerStorageResult off = LayerStorageModel(spec).run_periodic({1e-3, 40, 12});
  spec.plate_load = true;
  const LayerStorageResult on = LayerStorageModel(spec).run_periodic({1e-3, 40, 12});
  EXPECT_EQ(on.load_captured, 0.0);
  EXPECT_EQ(on.steps, off.steps);
  for (std::size_t b = 0; b < on.depth.size(); ++b) {
    for (std::size_t i = 0; i < on.depth[b].size(); ++i) EXPECT_EQ(on.depth[b][i], off.depth[b][i]);
    EXPECT_EQ(on.mid_flux_ratio[b], off.mid_flux_ratio[b]);
  }
}
