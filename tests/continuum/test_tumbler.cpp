// Rotating tumbler (src/physics.md §2.2, §5): IS boxes, transport without numerical diffusion in
// the bed, mass, bounds, mixing, fills, the never-visited core, grid convergence, extremes, CLI.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "continuum/continuum_case.hpp"
#include "measure/intensity.hpp"
#include "continuum/runner.hpp"
#include "continuum/tumbler.hpp"
#include "measure/tumbler_boxes.hpp"
#include "time/cvode_integrator.hpp"

using namespace segflow;

namespace {

// The thesis drum with the `constant` closure, so the tests do not depend on a closure's fit.
const char* kBase = R"(
[geometry]
kind = "tumbler"
diameter = 0.15
fill = 0.5
[flow]
rpm = 12.0
dynamic_angle = 28.0
static_angle = 24.0
[species1]
d = 3e-3
rho = 2500.0
[species2]
d = 3e-3
rho = 7900.0
[numerics]
cells_along = 32
cells_across = 16
[closure]
model = "constant"
)";

std::unique_ptr<LoadedCase> load(std::vector<std::string> sets, const std::string& base = kBase) {
  std::vector<Override> o;
  for (const auto& s : sets) o.push_back(parse_override(s));
  return load_continuum_case(RawCase::from_string(base, "tumbler_test.toml"), o);
}

TumblerProblem& tumbler(LoadedCase& L) { return dynamic_cast<TumblerProblem&>(*L.problem); }

double period(LoadedCase& L) { return 2.0 * M_PI / tumbler(L).omega(); }

std::string with_closure(const std::string& closure_table) {
  std::string b = kBase;
  b.replace(b.find("[closure]"), std::string::npos, closure_table);
  return b;
}

}  // namespace

// ---------------------------------------------------------------- geometry and boxes

TEST(TumblerBoxes, SectionAndBoxAreasAreExact) {
  for (double fill : {0.05, 0.1, 0.3, 0.5, 0.75, 0.9, 0.95}) {
    const DrumSection s = DrumSection::from_fill(0.075, fill);
    // f = (Theta - sin Theta)/(2 pi) by construction; the area is f pi R^2.
    EXPECT_NEAR((s.Theta - std::sin(s.Theta)) / (2 * M_PI), fill, 1e-14);
    EXPECT_NEAR(s.area(), fill * M_PI * s.R * s.R, 1e-15);
    // The exact rectangle integral over the bounding box is the whole segment.
    EXPECT_NEAR(s.area_in_rectangle(-1, 1, -1, 1), s.area(), 1e-15);
    for (double a : {0.004, 0.01, 0.023}) {
      const TumblerBoxGrid g(s, a);
      double sum = 0.0;
      for (const auto& b : g.boxes()) {
        sum += b.area;
        EXPECT_GE(b.area, 0.5 * a * a * (1 - 1e-12));
      }
      // The boxes tile F: their exact areas add up to the segment area (round-off only).
      EXPECT_NEAR(sum / s.area(), 1.0, 1e-12) << "fill " << fill << ", a " << a;
    }
  }
}

TEST(TumblerBoxes, PointLookupMatchesSquaresAndAreas) {
  // Monte Carlo over the bounding box: the fraction of points in each box estimates its area.
  const DrumSection s = DrumSection::from_fill(0.075, 0.5);
  const TumblerBoxGrid g(s, 0.01);
  EXPECT_EQ(g.size(), 86u);  // 2 x 43: the half disk of R = 7.5 cm in 1 cm squares, slivers merged
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-s.R, s.R), uy(s.h - s.R, 0.0);
  const int n = 400000;
  std::vector<double> hits(g.size(), 0.0);
  int inside = 0;
  for (int k = 0; k < n; ++k) {
    const double x = ux(rng), y = uy(rng);
    const int b = g.box_of(x, y);
    EXPECT_EQ(b >= 0, s.contains(x, y));
    if (b < 0) continue;
    ++inside;
    hits[static_cast<std::size_t>(b)] += 1.0;
    EXPECT_EQ(b, g.box_of_square(static_cast<int>(std::floor(x / 0.01)), static_cast<int>(std::floor(-y / 0.01))));
  }
  const double box_area = 2 * s.R * (s.R - s.h) / n;
  for (std::size_t b = 0; b < g.size(); ++b) {
    // Binomial standard error of a box's area: sqrt(p n) * box_area; 5 sigma.
    const double expect = g.boxes()[b].area, sigma = std::sqrt(expect / box_area) * box_area;
    EXPECT_NEAR(hits[b] * box_area, expect, 5 * sigma) << "box " << b;
  }
  EXPECT_NEAR(inside * box_area, s.area(), 5 * std::sqrt(inside) * box_area);
}

// ---------------------------------------------------------------- kinematics and bed

TEST(Tumbler, LayerScalesFollowEq33AndThinLayer) {
  auto L = load({});
  auto& T = tumbler(*L);
  const double g = 9.81, d = 3e-3, th = 28 * M_PI / 180, ths = 24 * M_PI / 180;
  const double gdot = 1.36 * std::sqrt(g * std::sin(th - ths) / (d * std::cos(ths)));  // Eq. 3-3
  EXPECT_NEAR(T.shear_rate(), gdot, 1e-12 * gdot);
  EXPECT_NEAR(T.delta0(), 0.075 * std::sqrt(T.omega() / gdot), 1e-15);
  EXPECT_NEAR(T.section().h, 0.0, 1e-15);  // half full: the axis lies on the surface
  const auto reg = T.regime();
  EXPECT_NEAR(reg["Froude"].get<double>(), T.omega() * T.omega() * 0.075 / 9.81, 1e-15);
  EXPECT_GT(reg["I_max"].get<double>(), reg["I_min"].get<double>());
}

TEST(Tumbler, StreamtubeGridTilesTheLayerAndIsDivergenceFree) {
  // The streamtube cells' exact areas add up to the half ellipse under delta(x), pi delta0 L / 2,
  // and the discrete velocity is divergence-free: a uniform state with w_s = 0 does not change,
  // in the delay system and in its steady limit. Grids with one and two columns per crossing.
  for (const auto& [nx, ny] : std::vector<std::pair<int, int>>{{32, 16}, {56, 28}, {64, 16}, {12, 2}}) {
    auto L = load({"closure.w_s=0", "diffusion.model=constant", "diffusion.D=1e-4", "initial.state=mixed",
                   "numerics.cells_along=" + std::to_string(nx), "numerics.cells_across=" + std::to_string(ny)});
    auto& T = tumbler(*L);
    const auto c = T.initial_state();
    const std::size_t n_layer = T.size() - static_cast<std::size_t>(nx / 2);
    long double area = 0.0L;
    for (std::size_t i = 0; i < n_layer; ++i) area += T.mass_weights()[i];
    const double exact = M_PI * T.delta0() * T.section().L / 2.0;
    EXPECT_NEAR(static_cast<double>(area), exact, 1e-13 * exact) << nx << "x" << ny;
    EXPECT_EQ(n_layer, static_cast<std::size_t>(ny * (ny + 1) * (nx / (2 * ny))))  // M(M+1) per column per crossing
        << nx << "x" << ny;
    std::vector<double> g(T.size());
    T.rhs(0.0, c.data(), g.data());
    const double rate = T.omega() * T.section().L / T.delta0();  // psi flux / cell size, ~U/A
    for (std::size_t i = 0; i < g.size(); ++i) ASSERT_NEAR(g[i], 0.0, 1e-12 * rate) << "row " << i << " of " << nx << "x" << ny;
    T.steady_system()->rhs(0.0, c.data(), g.data());
    for (std::size_t i = 0; i < g.size(); ++i) ASSERT_NEAR(g[i], 0.0, 1e-12 * rate) << "steady row " << i;
  }
}

TEST(Tumbler, PureTransportKeepsIntensityOverOneRevolution) {
  // D = w_s = 0 and species on separate orbits: the exact solution is steady, so any change of
  // IS after one revolution is numerical diffusion (layer) or error of the bed delay line.
  const double T = 5.0;  // 12 RPM
  std::vector<double> loss;
  for (const char* grid : {"32", "56"}) {
    const std::string nx = grid, ny = std::string(grid) == "32" ? "16" : "28";
    auto L = load({"closure.w_s=0", "diffusion.model=constant", "diffusion.D=0", "initial.state=segregated",
                   "initial.layout=radial", "numerics.t_end=5", "numerics.cells_along=" + nx, "numerics.cells_across=" + ny});
    const auto r = run_continuum(*L->problem, L->numerics);
    ASSERT_NEAR(r.t_final, T, 1e-9 * T);
    const double IS0 = r.IS.front(), IS1 = r.IS.back();
    std::printf("pure transport %sx%s: IS(0) = %.6f, IS(T) = %.6f, change %.3f %%\n", nx.c_str(), ny.c_str(), IS0, IS1,
                100 * (IS1 / IS0 - 1));
    EXPECT_GT(IS0, 0.3);  // a sharp radial step on ~86 boxes
    EXPECT_LT(IS1, IS0 * (1 + 1e-9));  // transport cannot sharpen the profile
    EXPECT_LT(r.mass_error, 1e-12);
    loss.push_back(1 - IS1 / IS0);
  }
  // Issue 4 asks for 1 %. The bed (a delay line) adds no diffusion, and the layer's cells are
  // bounded by streamlines, so advection never crosses them; what is left is the one tube that
  // holds the step (its cells average the two species) and its bed band. Measured: 0.62 % at
  // 32 x 16, 0.20 % at the default 56 x 28 (the mapped eta grid before it lost 3.6 %).
  EXPECT_LT(loss[0], 0.01);
  EXPECT_LT(loss[1], 0.01);
  EXPECT_LT(loss[1], 0.5 * loss[0]);  // the mixed tube is thinner on the finer grid
}

TEST(Tumbler, HalvesReturnAfterOneRevolutionOfTheBed) {
  // A step across the drum with D = w_s = 0: mass exact, bounds kept, and the IS stays finite.
  auto L = load({"closure.w_s=0", "diffusion.model=constant", "diffusion.D=0", "initial.state=segregated",
                 "initial.layout=halves", "numerics.t_end=2.5", "numerics.rtol=1e-5"});
  const auto r = run_continuum(*L->problem, L->numerics);
  EXPECT_LT(r.mass_error, 1e-12);
  EXPECT_GE(r.c_min, -1e-6);
  EXPECT_LE(r.c_max, 1 + 1e-6);
}

TEST(Tumbler, MassConservedAndBoundsKeptUnderStrongSegregation) {
  // w_s delta0 / D ~ 45: sharp fronts, c driven to 0 and 1 (half a revolution).
  auto L = load({"closure.w_s=0.02", "initial.state=segregated", "initial.layout=horizontal", "numerics.t_end=2.5", "numerics.rtol=1e-5"});
  const auto r = run_continuum(*L->problem, L->numerics);
  std::printf("strong segregation: mass error %.3g, c in [%.3g, 1 + %.3g]\n", r.mass_error, r.c_min, r.c_max - 1);
  EXPECT_LT(r.mass_error, 1e-12);
  // The semi-discrete scheme is bounded (limited MUSCL + Godunov); BDF may overshoot by its
  // local error, bounded by the tolerances (rtol = 1e-6).
  EXPECT_GE(r.c_min, -1e-6);
  EXPECT_LE(r.c_max, 1.0 + 1e-6);
  EXPECT_GT(r.IS.back(), 0.3);  // it stayed segregated
}

TEST(Tumbler, DiffusionAloneMixesToZeroIntensity) {
  // D = 2e-4 m^2/s (25 x Savage) so that mixing takes a few revolutions, not hundreds.
  auto L = load({"closure.w_s=0", "diffusion.model=constant", "diffusion.D=2e-4", "initial.state=segregated",
                 "initial.layout=horizontal", "numerics.t_end=60", "numerics.rtol=1e-5"});
  const auto r = run_continuum(*L->problem, L->numerics);
  std::printf("mixing: IS(0) = %.4f, IS_final = %.3g at t = %.1f s\n", r.IS.front(), r.IS_final, r.t_final);
  EXPECT_GT(r.IS.front(), 0.4);
  // Twelve revolutions of diffusion-only mixing: IS falls by more than an order of magnitude.
  EXPECT_LT(r.IS_final, 0.05 * r.IS.front());
  EXPECT_LT(r.mass_error, 1e-12);
}

TEST(Tumbler, Fill075CoreKeepsItsInitialStateExactly) {
  auto L = load({"geometry.fill=0.75", "closure.w_s=0.005", "initial.state=segregated", "initial.layout=halves",
                 "output.box_size=0.004", "numerics.rtol=1e-4"});
  auto& T = tumbler(*L);
  const double rc = T.core_radius(), a = 0.004, Tp = period(*L);
  ASSERT_GT(rc, 0.01);  // |h| - delta0
  // Boxes made of one square lying wholly inside the core circle.
  std::vector<std::size_t> core_boxes;
  for (std::size_t b = 0; b < T.boxes().size(); ++b) {
    const auto& bx = T.boxes().boxes()[b];
    if (bx.squares.size() != 1) continue;
    bool in = true;
    for (double dx : {-0.5, 0.5})
      for (double dy : {-0.5, 0.5}) in = in && std::hypot(bx.cx + dx * a, bx.cy + dy * a - T.section().h) < rc;
    if (in) core_boxes.push_back(b);
  }
  ASSERT_GE(core_boxes.size(), 8u);
  L->numerics.t_end = Tp;
  const auto c0 = L->problem->initial_state();
  const auto C0 = L->problem->box_concentrations(0.0, c0.data());
  const auto r = run_continuum(*L->problem, L->numerics);
  const auto C1 = L->problem->box_concentrations(r.t_final, r.c_final.data());
  const auto Cq = L->problem->box_concentrations(0.25 * Tp, r.c_final.data());  // the core part only depends on t
  int differ_quarter = 0, species_mix = 0;
  for (auto b : core_boxes) {
    EXPECT_EQ(C1[b], C0[b]) << "core box " << b;  // the core turned once, rigidly, untouched
    differ_quarter += Cq[b] != C0[b];
    species_mix |= (C0[b] == 0.0 ? 1 : 0) | (C0[b] == 1.0 ? 2 : 0);
  }
  EXPECT_GT(differ_quarter, 0);  // the x = x* interface crosses the core and turns with it
  EXPECT_EQ(species_mix, 3);  // both species in the core at t = 0
  double change = 0.0;  // elsewhere segregation changed the boxes
  for (std::size_t b = 0; b < C0.size(); ++b) change = std::max(change, std::abs(C1[b] - C0[b]));
  EXPECT_GT(change, 0.1);
  EXPECT_LT(r.mass_error, 1e-12);
}

TEST(Tumbler, LowAndHighFillRunStably) {
  for (const char* fill : {"0.1", "0.9"}) {
    auto L = load({std::string("geometry.fill=") + fill, "initial.state=segregated", "numerics.t_end=2.5", "numerics.rtol=1e-5"});
    ContinuumResult r;
    ASSERT_NO_THROW(r = run_continuum(*L->problem, L->numerics)) << fill;
    EXPECT_LT(r.mass_error, 1e-12) << fill;
    EXPECT_GE(r.c_min, -1e-6) << fill;
    EXPECT_LE(r.c_max, 1 + 1e-6) << fill;
    EXPECT_GT(r.IS.back(), 0.0);
  }
}

TEST(Tumbler, ExtremesStayStable) {
  // The start of a segregated run (fronts are sharpest), 1 s or a quarter turn: no CVODE failure,
  // mass to round-off, no overshoot beyond the solver tolerance.
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases{
      {"layer Pe 1e4", {"closure.w_s=0.05", "diffusion.model=constant", "diffusion.D=9.07e-8", "numerics.t_end=1"}},  // w delta0 / D
      {"0.5 RPM", {"flow.rpm=0.5", "numerics.t_end=30"}},  // a quarter revolution
      {"edge of rolling, Fr = 1e-2", {"flow.rpm=10.92", "numerics.t_end=1"}},
      {"18 RPM (thesis maximum)", {"flow.rpm=18", "numerics.t_end=1"}}};
  for (const auto& [label, sets] : cases) {
    auto s = sets;
    s.insert(s.end(), {"initial.state=segregated", "numerics.rtol=1e-4", "numerics.atol=1e-8"});
    auto L = load(s);
    ContinuumResult r;
    ASSERT_NO_THROW(r = run_continuum(*L->problem, L->numerics)) << label;
    std::printf("%s: Pe %.3g, steps %ld, c in [%.2g, 1 + %.2g], mass %.2g\n", label.c_str(),
                L->problem->regime()["Peclet"].get<double>(), r.stats.steps, r.c_min, r.c_max - 1, r.mass_error);
    EXPECT_LT(r.mass_error, 1e-12) << label;
    EXPECT_GE(r.c_min, -1e-4) << label;  // rtol = 1e-4
    EXPECT_LE(r.c_max, 1 + 1e-4) << label;
  }
}

// ---------------------------------------------------------------- steady solve (Newton)

namespace {
const std::string kMainCase = std::string(SEGFLOW_SOURCE_DIR) + "/cases/tumbler.toml";

std::unique_ptr<LoadedCase> load_main(std::vector<std::string> sets) {
  std::vector<Override> o;
  for (const auto& s : sets) o.push_back(parse_override(s));
  return load_continuum_case(RawCase::from_file(kMainCase), o);
}

// Time integration of the full delay system from a steady root (with a bed that has held it
// forever) to time t: the largest change of c and the IS then.
struct RootDrift {
  double max_dc = 0.0, IS = 0.0;
};
RootDrift drift_from_root(TumblerProblem& T, const std::vector<double>& root, double t, double rtol, double atol) {
  T.adopt_steady_state(0.0, root.data());
  IntegratorOptions io;
  io.rtol = rtol;
  io.atol = atol;
  io.max_step = T.max_step();
  CvodeIntegrator cv(T, root, 0.0, io);
  cv.advance_to(t);
  RootDrift d;
  for (std::size_t i = 0; i < root.size(); ++i) d.max_dc = std::max(d.max_dc, std::abs(cv.state()[i] - root[i]));
  d.IS = intensity_of_segregation(T.box_concentrations(t, cv.state())).IS;
  return d;
}
}  // namespace

TEST(TumblerSteady, NewtonRootIsAFixedPointOfTheDelaySystem) {
  // The Newton path solves the steady limit of the delay equations (inflow = mirror outflow).
  // If that limit is right, time integration of the full delay system started from the root,
  // with a bed history that has held it forever, stays there: over one revolution the state may
  // move only by the Newton residual (max|G|/lambda < 0.1 steady_tol) times the elapsed
  // relaxation times, plus the integrator's tolerance.
  auto L = load({"closure.w_s=0.01", "numerics.rtol=1e-7", "numerics.atol=1e-10"});
  const auto r = run_continuum(*L->problem, L->numerics);
  ASSERT_TRUE(r.newton.converged) << r.newton.message;
  ASSERT_NE(r.path.find("KINSOL"), std::string::npos) << r.path;
  EXPECT_LT(r.mass_error, 1e-12);
  EXPECT_GE(*std::min_element(r.c_final.begin(), r.c_final.end()), 0.0);
  EXPECT_LE(*std::max_element(r.c_final.begin(), r.c_final.end()), 1.0);
  EXPECT_GT(r.IS_steady, 0.1);  // segregated: w_s delta0 / D ~ 22

  const RootDrift d = drift_from_root(tumbler(*L), r.c_final, period(*L), 1e-8, 1e-11);
  std::printf("steady root: IS %.8f, after one revolution of the delay system %.8f, max|dc| %.3g\n", r.IS_steady, d.IS,
              d.max_dc);
  EXPECT_LT(d.max_dc, 1e-5);
  EXPECT_NEAR(d.IS, r.IS_steady, 1e-6);
}

TEST(TumblerSteady, ColumnsDefaultToTwicePerStreamtube) {
  // cells_along unset (as in cases/tumbler.toml): 2 x cells_across, the finest grid whose every
  // tube meets the bottom at a column face; a count that is not a multiple is an input error.
  auto L = load_main({"numerics.cells_across=20"});
  EXPECT_EQ(tumbler(*L).cells_along(), 40u);
  EXPECT_EQ(tumbler(*L).cells_across(), 20u);
  EXPECT_EQ(tumbler(*load_main({})).cells_along(), 56u);
  EXPECT_THROW(load_main({"numerics.cells_across=20", "numerics.cells_along=50"}), InputError);
}

TEST(TumblerSteady, MainCaseSteadyISConvergesAtSecondOrderAndDefaultIsWithinOnePercent) {
  // The default main job (cases/tumbler.toml, rheology) on 28 x 14, 56 x 28 (default) and
  // 112 x 56 streamtube cells. The three give the observed order p; Richardson extrapolation
  // with it gives the grid-converged IS. Only cells_across matters: 96 x 24 and 48 x 24 agree to
  // 2e-6. Measured p = 1.82 here; the sequence 12/24/48/96 gives 1.13 then 1.52 (the sharp
  // segregation front sits at a different sub-cell position on each grid), and its extrapolation
  // agrees with this one to 0.04 % (validation/tumbler/NOTES.md).
  struct Run { long nx, ny; double IS; };
  std::vector<Run> runs{{28, 14, 0}, {56, 28, 0}, {112, 56, 0}};
  for (auto& g : runs) {
    auto L = load_main({"numerics.cells_along=" + std::to_string(g.nx), "numerics.cells_across=" + std::to_string(g.ny)});
    const auto r = run_continuum(*L->problem, L->numerics);
    ASSERT_TRUE(r.newton.converged) << g.nx << "x" << g.ny << ": " << r.newton.message;
    g.IS = r.IS_steady;
  }
  const double d1 = runs[1].IS - runs[0].IS, d2 = runs[2].IS - runs[1].IS;
  const double p = std::log2(d1 / d2);
  const double IS_inf = runs[2].IS + d2 / (std::pow(2.0, p) - 1.0);
  const double err_default = std::abs(runs[1].IS - IS_inf) / IS_inf;
  std::printf("steady IS: 28x14 %.6f, 56x28 %.6f, 112x56 %.6f; observed order %.2f; extrapolated %.6f; default error %.2f %%\n",
              runs[0].IS, runs[1].IS, runs[2].IS, p, IS_inf, 100 * err_default);
  EXPECT_GT(p, 1.0);  // MUSCL + Godunov: second order where smooth, first at the limited fronts
  EXPECT_LT(p, 2.6);
  EXPECT_LT(err_default, 0.01);  // issue 4: the default within 1 % of the grid-converged value
  EXPECT_LT(std::abs(runs[1].IS - runs[2].IS) / runs[2].IS, 0.01);
}

TEST(TumblerSteady, DensityAndSizeRatioExtremesStayBoundedAndConservative) {
  // The rheology closure from density ratio 1 to 20 and size ratio 1 to 0.2, the start of a
  // segregated run (half a revolution, where the fronts are sharpest): no CVODE failure, mass to
  // round-off, 0 <= c <= 1 (the projection keeps it exactly; the overshoot it removed is reported).
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases{
      {"density ratio 1 (no segregation term)", {"species2.rho=2500"}},
      {"density ratio 20", {"species1.rho=395"}},
      {"size ratio 0.5", {"species2.rho=2500", "species2.d=1.5e-3"}},
      {"size ratio 0.2", {"species2.rho=2500", "species2.d=6e-4"}}};
  for (const auto& [label, sets] : cases) {
    auto s = sets;
    s.insert(s.end(), {"initial.state=segregated", "numerics.t_end=2.5", "numerics.cells_along=32", "numerics.cells_across=16"});
    auto L = load_main(s);
    ContinuumResult r;
    ASSERT_NO_THROW(r = run_continuum(*L->problem, L->numerics)) << label;
    std::printf("%s: Pe %.3g, steps %ld, projected %ld (largest overshoot %.2g), c in [%.2g, 1 + %.2g], mass %.2g, IS %.3f\n",
                label.c_str(), L->problem->regime()["Peclet"].get<double>(), r.stats.steps, r.bound_repairs,
                r.max_bound_violation, r.c_min, r.c_max - 1, r.mass_error, r.IS_final);
    EXPECT_LT(r.mass_error, 1e-12) << label;
    EXPECT_GE(r.c_min, -1e-12) << label;
    EXPECT_LE(r.c_max, 1 + 1e-12) << label;
    EXPECT_GT(r.IS_final, 0.0) << label;
  }
}

TEST(TumblerSteady, SteadyStateDoesNotDependOnTheStart) {
  // Mixed, segregated and inverted starts carry the same mass (the split is placed on the model's
  // own volumes, not the geometric ones), so they must reach the same steady state. Before that
  // fix the starts differed by 0.4 % in IS. What is left is the 8 x 8 sub-sampling of the
  // initial cell averages: the split can only match c0 to ~1/(64 cells).
  std::vector<double> IS;
  for (const char* start : {"mixed", "segregated", "inverted"}) {
    auto L = load_main({std::string("initial.state=") + start, "numerics.cells_along=32", "numerics.cells_across=16",
                        "numerics.steady_tol=1e-8"});
    const auto r = run_continuum(*L->problem, L->numerics);
    ASSERT_TRUE(r.newton.converged) << start << ": " << r.newton.message;
    IS.push_back(r.IS_steady);
  }
  std::printf("steady IS from mixed %.6f, segregated %.6f, inverted %.6f\n", IS[0], IS[1], IS[2]);
  EXPECT_NEAR(IS[1], IS[0], 2e-4 * IS[0]);
  EXPECT_NEAR(IS[2], IS[0], 2e-4 * IS[0]);
}

TEST(TumblerSteady, TimePathDoesNotCallASharpStartSteady) {
  // A segregated start has dc/dt ~ 0 almost everywhere at t = 0; the time path's steady test used
  // to accept it after two steps (t = 3e-4 s, IS = the initial 0.48). It now waits for the
  // warm-up (one revolution): within two revolutions it either finds no steady state or finds one
  // after the first.
  auto L = load_main({"initial.state=segregated", "numerics.steady_solver=time", "numerics.t_max=10",
                      "numerics.cells_along=32", "numerics.cells_across=16"});
  const auto r = run_continuum(*L->problem, L->numerics);
  std::printf("time path from a segregated start: steady %d at t = %.3g s, IS %.4f (IS(0) = %.4f)\n", r.steady_reached,
              r.t_steady, r.IS_steady, r.IS.front());
  EXPECT_TRUE(!r.steady_reached || r.t_steady >= period(*L));
  EXPECT_GT(r.t_final, period(*L));
}

TEST(Tumbler, SegregationFasterThanFreeFallIsWarnedAbout) {
  // rheology-size at r = 1/2 gives w_s ~ 4 m/s, V_s = w_s/sqrt(g_n d) ~ 25 (models/NOTES.md,
  // doubt 1): the run says so. The thesis drum with its density contrast (V_s ~ 0.14) does not.
  auto has = [](const std::vector<std::string>& w) {
    return std::any_of(w.begin(), w.end(), [](const std::string& s) { return s.find("faster than free fall") != std::string::npos; });
  };
  // (The thesis' printed size constants; the dem-fit set's A is fitted to the DEM, V_s ~ 0.04.)
  auto size = load_main({"species2.rho=2500", "species2.d=1.5e-3", "closure.parameter_set=thesis"});
  EXPECT_TRUE(has(size->problem->warnings()));
  auto main = load_main({});
  EXPECT_FALSE(has(main->problem->warnings()));
}

TEST(TumblerSteady, HighPecletSteadyStateByFirstOrderContinuation) {
  // rheology-size at r = 0.9 (layer Pe ~ 4e3): Newton on the second-order scheme fails (its
  // limiters switch in the one tube that holds the front), the first-order donor-acceptor scheme
  // converges, and Newton from its root finds the second-order steady state. That state is a
  // fixed point of the delay system: half a revolution from it moves c by little.
  auto L = load_main({"species2.rho=2500", "species2.d=2.7e-3", "closure.parameter_set=thesis"});  // thesis magnitude
  const auto r = run_continuum(*L->problem, L->numerics);
  std::printf("r = 0.9: %s; IS %.6f\n", r.path.c_str(), r.IS_steady);
  ASSERT_TRUE(r.newton.converged) << r.newton.message;
  EXPECT_NE(r.path.find("from the first-order scheme's steady state"), std::string::npos) << r.path;
  EXPECT_LT(r.mass_error, 1e-12);
  EXPECT_GE(*std::min_element(r.c_final.begin(), r.c_final.end()), -1e-12);  // the conservative repair, to round-off
  EXPECT_LE(*std::max_element(r.c_final.begin(), r.c_final.end()), 1.0 + 1e-12);
  const RootDrift d = drift_from_root(tumbler(*L), r.c_final, 0.5 * period(*L), 1e-6, 1e-9);
  std::printf("half a revolution from the root: max|dc| %.3g, IS %.6f\n", d.max_dc, d.IS);
  EXPECT_LT(d.max_dc, 1e-5);
  EXPECT_NEAR(d.IS, r.IS_steady, 1e-6);
}
