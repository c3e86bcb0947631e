// The continuum baffled drum (issue 13 §2, continuum/baffled_tumbler.hpp): the baffle's layer
// flow is divergence-free cell by cell and leaves the bed's fluxes alone while it cuts the
// layer; mass is conserved to round-off and 0 <= c <= 1 through a cut; the periodic solve
// reaches a state that repeats; the period statistics are exact on a known series; the new keys
// are checked with a clear error (exit 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "continuum/baffle_periodic.hpp"
#include "continuum/baffled_tumbler.hpp"
#include "continuum/continuum_case.hpp"
#include "continuum/sweep.hpp"
#include "parallel/mpi_sweep.hpp"
#include "time/cvode_integrator.hpp"
#include "../cli_run.hpp"

using namespace segflow;
namespace fs = std::filesystem;

namespace {

// The DEM baffled drum's geometry (cases/tumbler_baffle.toml) on a coarse grid, constant w_s so
// that the test does not depend on a closure's fit.
const char* kBase = R"(
[geometry]
kind = "tumbler_baffle"
diameter = 0.06
fill = 0.512
baffle_length = 0.5
[flow]
rpm = 16.0
dynamic_angle = 29.9
shear_rate = 17.0
[species1]
d = 3e-3
rho = 2500.0
[species2]
d = 3e-3
rho = 7900.0
[closure]
model = "constant"
w_s = 2e-3
[numerics]
cells_across = 8
rtol = 1e-7
atol = 1e-10
[output]
box_size = 0.009
)";

std::unique_ptr<LoadedCase> load(std::vector<std::string> sets = {}) {
  std::vector<Override> o;
  for (const auto& s : sets) o.push_back(parse_override(s));
  return load_continuum_case(RawCase::from_string(kBase, "baffle_test.toml"), o);
}

BaffledTumblerProblem& baffled(LoadedCase& L) { return dynamic_cast<BaffledTumblerProblem&>(*L.problem); }

// Times (s) in one revolution at which the plate lies inside the layer at some column.
std::vector<double> cut_times(const BaffledTumblerProblem& B, int samples = 720) {
  std::vector<double> t;
  LayerFlow f;
  for (int k = 0; k < samples; ++k) {
    const double tk = B.period() * (k + 0.5) / samples;
    if (B.kinematics().flow_at(tk, f)) t.push_back(tk);
  }
  return t;
}

}  // namespace

// Every cell's net advective outflow is zero (to round-off of its largest face flux) at every
// time the plate cuts the layer, and the bottom fluxes, which feed the bed's delay line, are
// the grid's own: the cut changes the flow inside the layer only.
TEST(BaffleKinematics, CutFlowIsDivergenceFreeAndLeavesTheBedAlone) {
  auto L = load();
  auto& B = baffled(*L);
  const StreamtubeGrid& g = B.grid();
  const auto times = cut_times(B);
  ASSERT_GT(times.size(), 10u);  // the R/2 baffle cuts this half-full layer near both chord ends
  LayerFlow f;
  double worst = 0.0, changed = 0.0;
  for (double t : times) {
    ASSERT_TRUE(B.kinematics().flow_at(t, f));
    ASSERT_EQ(f.U.size(), g.face_flux().size());
    for (std::size_t i = 0; i < g.cells_along(); ++i)
      for (std::size_t j = 0; j < g.cells_per_column()[i]; ++j) {
        const std::size_t n = g.cell(i, j), lf = g.left_face()[n], rf = g.right_face()[n];
        const double in_l = lf == StreamtubeGrid::kNone ? 0.0 : f.U[lf];
        const double out_r = rf == StreamtubeGrid::kNone ? 0.0 : f.U[rf];
        const double in_b = j == 0 ? g.bottom_flux()[i] : f.G[g.vface(i, j)];
        const double out_t = j + 1 == g.cells_per_column()[i] ? 0.0 : f.G[g.vface(i, j + 1)];
        const double scale = std::max({std::abs(in_l), std::abs(out_r), std::abs(in_b), std::abs(out_t), 1e-30});
        worst = std::max(worst, std::abs(out_r - in_l + out_t - in_b) / scale);
      }
    for (std::size_t k = 0; k < f.U.size(); ++k) {
      EXPECT_GE(f.U[k], 0.0);  // the layer still flows downstream along every tube (none reverses)
      changed = std::max(changed, std::abs(f.U[k] - g.face_flux()[k]) / g.face_flux()[k]);
    }
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(changed, 0.05);  // the cut does move the flow
  // Outside the cut the steady flow of the grid holds: the plate is in the layer for part of a revolution only.
  EXPECT_LT(times.size(), 720u / 2);
}

// The flow is periodic with one revolution, and the plate is where the geometry says: at the
// baffle angle where its root meets the downstream chord end it lies along the surface.
TEST(BaffleKinematics, PeriodicAndGeometric) {
  auto L = load();
  auto& B = baffled(*L);
  LayerFlow a, b;
  for (double t : cut_times(B, 90)) {
    ASSERT_TRUE(B.kinematics().flow_at(t, a));
    ASSERT_TRUE(B.kinematics().flow_at(t + 3.0 * B.period(), b));
    for (std::size_t k = 0; k < a.U.size(); ++k) EXPECT_NEAR(a.U[k], b.U[k], 1e-9 * (std::abs(a.U[k]) + 1e-12));
  }
  const DrumSection& s = B.section();
  const double R = s.R, l = B.baffle().spec.length;
  // Root at the wall, tip at R - l, both at the same direction from the axis.
  for (double beta : {0.3, 1.7, 4.0}) {
    const auto r = B.kinematics().root(beta), t = B.kinematics().tip(beta);
    EXPECT_NEAR(std::hypot(r.x, r.y - s.h), R, 1e-15);
    EXPECT_NEAR(std::hypot(t.x, t.y - s.h), R - l, 1e-15);
    EXPECT_NEAR(std::atan2(r.y - s.h, r.x), std::atan2(t.y - s.h, t.x), 1e-12);
  }
}

// Pure transport (w_s = D = 0) of a uniform state through a cut: the discrete flow is
// divergence-free, so c stays uniform to round-off; then with segregation, species mass is
// conserved to round-off and 0 <= c <= 1 while the baffle cuts in and out.
TEST(BaffledTumbler, MassAndBoundsThroughACut) {
  {
    auto L = load({"closure.w_s=0", "diffusion.k_D=0"});
    auto& B = baffled(*L);
    std::vector<double> c(B.size(), 0.5), d(B.size());
    B.restart(c.data());
    double worst = 0.0;
    for (double t : cut_times(B, 90)) {
      B.rhs(t, c.data(), d.data());
      for (double v : d) worst = std::max(worst, std::abs(v));
    }
    EXPECT_LT(worst * B.period(), 1e-11);
  }
  auto L = load();
  auto& B = baffled(*L);
  auto c0 = B.initial_state();
  B.restart(c0.data());
  IntegratorOptions io;
  io.rtol = 1e-7;
  io.atol = 1e-10;
  io.max_step = B.max_step();
  CvodeIntegrator cv(B, c0, 0.0, io);
  const auto times = cut_times(B);
  const double t_end = times.back() + 0.05 * B.period();  // through both cuts of the first revolution
  double worst_mass = 0.0, lo = 1.0, hi = 0.0;
  while (cv.time() < t_end) {
    cv.step(t_end);
    worst_mass = std::max(worst_mass, B.mass_error(cv.state()));
    const auto [a, b] = B.bounds(cv.state());
    lo = std::min(lo, a);
    hi = std::max(hi, b);
  }
  EXPECT_LT(worst_mass, 1e-12);
  EXPECT_GE(lo, -1e-6);  // BDF overshoot at rtol 1e-7, before any projection
  EXPECT_LE(hi, 1.0 + 1e-6);
}

// The periodic solve: the change per revolution falls below numerics.periodic_tol, the last
// revolution repeats (one more revolution from the final state changes it by less than the
// tolerance), IS varies over the revolution, mass and bounds hold.
TEST(BaffledTumbler, PeriodicSolveReachesAStateThatRepeats) {
  auto L = load({"numerics.periodic_tol=1e-5"});
  const ContinuumResult r = run_continuum_case(*L);
  const PeriodicSummary& p = r.periodic;
  ASSERT_TRUE(p.on);
  ASSERT_TRUE(p.converged) << r.path;
  EXPECT_LT(p.change_per_period.back(), 1e-5);
  EXPECT_GE(p.periods, 2);
  EXPECT_LE(p.periods_to_IS, p.periods);
  EXPECT_LT(p.IS_min, p.IS_mean);
  EXPECT_GT(p.IS_max, p.IS_mean);
  EXPECT_NEAR(p.IS_phase_mean, p.IS_mean, 0.5 * (p.IS_max - p.IS_min));
  EXPECT_LT(r.mass_error, 1e-12);
  EXPECT_GE(r.c_min, -1e-9);
  EXPECT_LE(r.c_max, 1.0 + 1e-9);
  EXPECT_GT(r.stats.steps, 0);
  // The change per revolution decays (the approach to the periodic state is about geometric).
  EXPECT_LT(p.change_per_period.back(), 0.1 * p.change_per_period.front());
  // One more revolution from the final state (its bed history is the solve's own).
  auto& B = baffled(*L);
  std::vector<double> c = r.c_final;
  IntegratorOptions io;
  io.rtol = 1e-7;
  io.atol = 1e-10;
  io.max_step = B.max_step();
  CvodeIntegrator cv(B, c, r.t_final, io);
  cv.advance_to(r.t_final + B.period());
  double d = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) d = std::max(d, std::abs(cv.state()[i] - c[i]));
  EXPECT_LT(d, 2e-5);
}

// The period statistics on IS(t) = a + b sin(2 pi t / T): time mean a, min a - b, max a + b, and
// bin p's mean a + b (cos(2 pi p / P) - cos(2 pi (p+1) / P)) P / (2 pi), sampled unevenly.
TEST(PeriodicSummary, ExactOnASine) {
  const double a = 0.3, b = 0.05, T = 2.0;
  std::vector<double> t, x;
  for (int k = 0; k <= 4000; ++k) {
    const double tk = 3.0 * T * std::pow(k / 4000.0, 0.9);
    t.push_back(tk);
    x.push_back(a + b * std::sin(2 * M_PI * tk / T));
  }
  PeriodicSummary s;
  summarise_last_period(t, x, T, 0.0, 12, s);
  EXPECT_NEAR(s.IS_mean, a, 1e-6);
  EXPECT_NEAR(s.IS_min, a - b, 1e-5);
  EXPECT_NEAR(s.IS_max, a + b, 1e-5);
  ASSERT_EQ(s.IS_phase.size(), 12u);
  for (int p = 0; p < 12; ++p) {
    const double exact = a + b * (std::cos(2 * M_PI * p / 12.0) - std::cos(2 * M_PI * (p + 1) / 12.0)) * 12.0 / (2 * M_PI);
    EXPECT_NEAR(s.IS_phase[p], exact, 1e-5) << "bin " << p;
  }
  EXPECT_NEAR(s.IS_phase_mean, a, 1e-5);
}

// Bad values of the new keys: exit 2, the key and its range named, no output written.
TEST(BaffledTumbler, BadBaffleKeysExitTwoNamingKeyAndRange) {
  const fs::path dir = fs::temp_directory_path() / ("segflow_baffle_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "b.toml") << kBase;
  const std::string c = "--case '" + (dir / "b.toml").string() + "' --out '" + (dir / "o.h5").string() + "' ";
  for (const auto& [set, key, range] : std::vector<std::array<std::string, 3>>{
           {"geometry.baffle_length=1.5", "geometry.baffle_length", "1"},
           {"geometry.baffle_length=0", "geometry.baffle_length", "0.05"},
           {"geometry.baffle_angle=-10", "geometry.baffle_angle", "360"},
           {"numerics.periodic_tol=0", "numerics.periodic_tol", "1e-12"},
           {"numerics.max_periods=0", "numerics.max_periods", "100000"},
           {"output.phase_bins=0", "output.phase_bins", "3600"}}) {
    const test::CliResult r = test::run_segflow(c + "--set " + set, dir);
    EXPECT_EQ(r.status, 2) << set << ": " << r.output;
    EXPECT_NE(r.output.find(key), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(range), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "o.h5"));
  }
  // A typo'd key is refused too (the schema knows the baffle's keys).
  const test::CliResult r = test::run_segflow(c + "--set geometry.baffle_lenght=0.5", dir);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("baffle_length"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

// `segflow sweep` over a baffled drum tabulates the period mean and says so: its CSV columns
// and plot label are the period-mean IS's, the value is the run's IS_period_mean; a steady
// drum's sweep keeps IS_steady and "steady IS".
TEST(BaffledTumbler, SweepLabelsThePeriodMeanIS) {
  const fs::path dir = fs::temp_directory_path() / ("segflow_baffle_sweep_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "b.toml") << kBase;
  const SweepResult s = run_sweep((dir / "b.toml").string(), {}, {parse_sweep_axis("geometry.baffle_length=0.5")}, 1, false);
  fs::remove_all(dir);
  ASSERT_EQ(s.points.size(), 1u);
  ASSERT_TRUE(s.points[0].ok) << s.points[0].error;
  EXPECT_TRUE(s.periodic);
  EXPECT_TRUE(parallel::table_of(s).periodic);
  EXPECT_STREQ(sweep_is_label(s.periodic), "period-mean IS");
  const std::string csv = sweep_csv(s);
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(csv);
  for (std::string line, cell; std::getline(lines, line);) {
    rows.emplace_back();
    std::istringstream cells(line);
    while (std::getline(cells, cell, ',')) rows.back().push_back(cell);
  }
  ASSERT_EQ(rows.size(), 2u) << csv;
  EXPECT_EQ(csv.find("IS_steady"), std::string::npos) << csv;
  const auto col = std::find(rows[0].begin(), rows[0].end(), "IS_period_mean") - rows[0].begin();
  ASSERT_LT(col, static_cast<long>(rows[1].size())) << csv;
  const double mean = s.points[0].result.periodic.IS_mean;
  EXPECT_NEAR(std::stod(rows[1][col]), mean, 1e-9 * mean);  // printed to 10 digits
  EXPECT_EQ(rows[0][col + 1], "IS_normalized_period_mean");
  EXPECT_EQ(rows[0][col + 2], "IS_period_std");

  const SweepPlan steady = plan_sweep(SEGFLOW_SOURCE_DIR "/cases/tumbler.toml", {}, {parse_sweep_axis("flow.rpm=12")});
  EXPECT_FALSE(steady.result.periodic);
  EXPECT_STREQ(sweep_is_label(false), "steady IS");
  const std::string steady_csv = sweep_csv(steady.result);
  EXPECT_NE(steady_csv.find(",IS_steady,IS_steady_normalized,IS_steady_std,t_steady_s,steady_reached,"), std::string::npos);
  EXPECT_EQ(steady_csv.find("period"), std::string::npos);
}

// The process engineer's map, RPM x fill x baffle length, is one `segflow sweep` with three keys:
// each row of the three-key sweep is the point of a one-key sweep with the other two keys set,
// to the printed digits (the same computation), and more keys than the limit exit 2.
class BaffledSweepCli : public test::TempDirTest {};

TEST_F(BaffledSweepCli, ThreeKeysMapRpmFillAndBaffleLength) {
  write("b.toml", kBase);
  const std::string grid = " --set numerics.cells_across=6 --quiet --no-plots";
  const auto three = test::run_segflow("sweep --case b.toml --vary flow.rpm=8,16 --vary geometry.fill=0.45"
                                       " --vary geometry.baffle_length=0.3,0.8 --out three.csv" + grid, dir_);
  ASSERT_EQ(three.status, 0) << three.output;
  const auto one = test::run_segflow("sweep --case b.toml --set flow.rpm=16 --set geometry.fill=0.45"
                                     " --vary geometry.baffle_length=0.3,0.8 --out one.csv" + grid, dir_);
  ASSERT_EQ(one.status, 0) << one.output;
  auto rows_of = [&](const std::string& name) {
    std::vector<std::vector<std::string>> rows;
    std::ifstream in(dir_ / name);
    for (std::string line, cell; std::getline(in, line);) {
      rows.emplace_back();
      std::istringstream cells(line);
      while (std::getline(cells, cell, ',')) rows.back().push_back(cell);
    }
    return rows;
  };
  const auto t = rows_of("three.csv"), o = rows_of("one.csv");
  ASSERT_EQ(t.size(), 5u);  // header + 2 x 1 x 2 points, the last key fastest
  ASSERT_EQ(o.size(), 3u);
  EXPECT_EQ(t[0][0], "flow.rpm");
  EXPECT_EQ(t[0][1], "geometry.fill");
  EXPECT_EQ(t[0][2], "geometry.baffle_length");
  const auto col_t = std::find(t[0].begin(), t[0].end(), "IS_period_mean") - t[0].begin();
  const auto col_o = std::find(o[0].begin(), o[0].end(), "IS_period_mean") - o[0].begin();
  ASSERT_LT(col_t, static_cast<long>(t[0].size()));
  ASSERT_LT(col_o, static_cast<long>(o[0].size()));
  const std::vector<std::array<std::string, 3>> expect = {
      {"8", "0.45", "0.3"}, {"8", "0.45", "0.8"}, {"16", "0.45", "0.3"}, {"16", "0.45", "0.8"}};
  for (std::size_t r = 0; r < expect.size(); ++r)
    for (std::size_t a = 0; a < 3; ++a) EXPECT_EQ(t[r + 1][a], expect[r][a]) << "row " << r + 1;
  EXPECT_EQ(t[3][col_t], o[1][col_o]);  // rpm 16, baffle 0.3
  EXPECT_EQ(t[4][col_t], o[2][col_o]);  // rpm 16, baffle 0.8
  EXPECT_NE(t[3][col_t], t[4][col_t]);  // the baffle length reached the run

  const auto five = test::run_segflow("sweep --case b.toml --vary flow.rpm=8 --vary geometry.fill=0.45"
                                      " --vary geometry.baffle_length=0.3 --vary flow.shear_rate=17"
                                      " --vary flow.dynamic_angle=29.9 --out five.csv" + grid, dir_);
  EXPECT_EQ(five.status, 2) << five.output;
  EXPECT_NE(five.output.find("one to 4 --vary options, got 5"), std::string::npos) << five.output;
  EXPECT_FALSE(fs::exists(dir_ / "five.csv"));
}
