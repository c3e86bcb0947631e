// Speed-accuracy benchmark of the continuum solver (issue 14; not a test). In one process:
//  1. A/B alternation on the main job (cases/tumbler.toml, rheology): A = the old path
//     (numerics.grid_sequencing = false: one-revolution warm-up on the case's grid), B = the
//     default (grid sequencing); CPU and wall of run_continuum alone, min/median/max.
//  2. Cost against IS error: the tumbler on grids M = 14 .. 112 (B) and 14 .. 56 (A), with
//     numerics.accuracy, and without t_steady (C: numerics.t_steady = none, M = 14 .. 224); the shear cell (constant closure, exact logistic profile, Pe = 20) on
//     25 .. 800 cells. Errors against the tumbler's three-grid extrapolation (28/56/112) and the
//     shear cell's exact IS.
// Writes <out>.csv and <out>.png (CPU time against relative IS error, log-log, default marked).
// Run: ./build/validation/tumbler/speed_accuracy_tumbler validation/tumbler/speed_accuracy [repeats] [main]
// (`main`: part 1 alone, nothing written; `one key=value ...`: one configuration, repeats times;
// `decay key=value ...`: the slowest real and complex modes of the linearised delay system against
// IS(t); `ab setsA... / setsB...`: A and B alternated, repeats times each (a set env:NAME=VALUE
// sets an environment variable for that run); `series key=value ...`: the IS(t) series behind t_steady)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include "continuum/continuum_case.hpp"
#include "continuum/runner.hpp"
#include "core/case_paths.hpp"
#include "io/png_image.hpp"
#include "measure/intensity.hpp"
#include "time/delay_mode.hpp"
#include "time/delay_spectrum.hpp"
#include <complex>

using namespace segflow;

namespace {

double cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Run {
  double cpu = 0, wall = 0, IS = 0, t_steady = 0, decay = NAN;
  std::string decay_message;
  std::size_t grid = 0, samples = 0, unknowns = 0;  // samples: IS(t) series length (CVODE steps + 1)
  long newton_iters = 0, krylov_iters = 0, jac_evals = 0, residual_evals = 0;
  bool newton = false, time_path = false;  // converged by Newton; fell back to the time path
  std::vector<long> grid_iters;            // Newton iterations per grid of the sequence
  std::string path, cvode;  // cvode: the time integration's statistics (the companion's, with grid sequencing)
};

const char* kShearCell =
    "[geometry]\nkind = \"shear_cell\"\nheight = 0.135\n[closure]\nmodel = \"constant\"\nw_s = 0.001\n"
    "[diffusion]\nmodel = \"constant\"\nD = 6.75e-6\n[mixture]\nc0 = 0.3\n[output]\nboxes = 20\n";

// The slowest real mode of the delay system linearised at the root (time/delay_mode.hpp), its
// complex modes from starts spread over the circulation frequencies (time/delay_spectrum.hpp),
// and the rate at which IS(t) approaches its steady value over the second half of the series.
void decay_of(Run& x, ContinuumProblem& P, const ContinuumResult& r) {
  const DecayMode m = slowest_decay([&](double s) -> FvSystem& { return P.mode_system(s, r.c_final.data()); }, r.c_final,
                                    P.relaxation_rate());
  x.decay_message = m.message;
  const DelaySystem ds = linear_delay_system([&](double s) -> FvSystem& { return P.mode_system(s, r.c_final.data()); },
                                             r.c_final, P.delay_columns());
  double tau_mean = 0.0;
  for (const auto& [col, tau] : P.delay_columns()) tau_mean += tau / static_cast<double>(P.delay_columns().size());
  for (double re : {-0.5, -1.5})
    for (double m : {0.0, 0.5, 1.0, 1.5, 2.0, 3.0}) {
      const std::complex<double> l0(re * P.relaxation_rate(), 2.0 * M_PI * m / (tau_mean * 1.2));
      const ComplexMode cm = delay_mode_near(ds, l0);
      std::printf("  start %.3f%+.3fi: %s\n", l0.real(), l0.imag(), cm.message.c_str());
    }
  const std::size_t n = r.t.size(), k0 = n / 2;
  const double d0 = std::abs(r.IS[k0] - r.IS_steady), d1 = std::abs(r.IS[n - 1] - r.IS_steady);
  x.decay = n > 4 && d0 > 0 && d1 > 0 ? std::log(d0 / d1) / (r.t[n - 1] - r.t[k0]) : NAN;
}

Run run(const std::string& case_name, const std::vector<std::string>& sets, bool decay = false) {
  std::vector<Override> o;
  for (const auto& s : sets) o.push_back(parse_override(s));
  auto L = load_continuum_case(case_name == "shear_cell" ? RawCase::from_string(kShearCell, "shear_cell_exact")
                                                         : RawCase::from_file(resolve_case_path(case_name)),
                               o);
  const double c0 = cpu_s();
  const auto w0 = std::chrono::steady_clock::now();
  const ContinuumResult r = run_continuum_case(*L);
  Run x;
  x.cpu = cpu_s() - c0;
  x.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  x.IS = r.IS_steady;
  x.t_steady = r.t_steady;
  if (decay) decay_of(x, *L->problem, r);
  x.grid = L->problem->resolution();
  x.unknowns = L->problem->system().size();
  x.samples = r.t.size();
  x.newton_iters = r.newton.iters, x.krylov_iters = r.newton.krylov_iters;
  x.jac_evals = r.newton.jac_evals, x.residual_evals = r.newton.residual_evals;
  x.newton = r.newton.converged;
  x.time_path = r.path.find("time integration to steady state") != std::string::npos;
  for (const auto& g : r.grids) x.grid_iters.push_back(g.newton_iters);
  x.path = r.path;
  x.cvode = r.stats.summary();
  return x;
}


std::string stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  char b[96];
  std::snprintf(b, sizeof b, "%.4f / %.4f / %.4f", v.front(), v[v.size() / 2], v.back());
  return b;
}

// The shear cell's exact steady IS: D c' = w c (1 - c), Pe = wH/D = 20, c0 = 0.3, 20 boxes.
double shear_exact_IS() {
  const double H = 0.135, k = 20.0 / H, c0 = 0.3;
  auto F = [&](double y, double y0) {
    const double z = k * (y - y0);
    return (z > 0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z))) / k;
  };
  double lo = -10 * H, hi = 11 * H, y0 = 0;
  for (int it = 0; it < 200; ++it) {
    y0 = 0.5 * (lo + hi);
    ((F(H, y0) - F(0, y0)) / H > c0 ? lo : hi) = y0;
  }
  std::vector<double> boxes(20);
  for (int b = 0; b < 20; ++b) boxes[b] = (F((b + 1) * H / 20, y0) - F(b * H / 20, y0)) / (H / 20);
  return intensity_of_segregation(boxes).IS;
}

// `extremes repeats`: size ratios 0.2-0.9 and density ratios 1-20 on the default grid (the
// thesis parameter set, as GridSequencing.ExtremesReachTheNewtonPathWithoutTimeIntegration),
// round-robin over the configurations `repeats` times; one markdown row each. Extra sets
// (e.g. numerics.t_steady=none) apply to every configuration.
int extremes_table(int repeats, const std::vector<std::string>& extra) {
  std::vector<std::pair<std::string, std::string>> cfg;
  for (int k = 2; k <= 9; ++k) {
    char b[64];
    std::snprintf(b, sizeof b, "species2.d=%.1fe-3", 0.3 * k);
    cfg.push_back({"size ratio 0." + std::to_string(k), b});
  }
  for (int q : {1, 2, 5, 10, 20}) cfg.push_back({"density ratio " + std::to_string(q), "species1.rho=" + std::to_string(7900.0 / q)});
  std::vector<std::vector<double>> cpu(cfg.size()), wall(cfg.size());
  std::vector<Run> last(cfg.size());
  for (int rep = 0; rep < repeats; ++rep)
    for (std::size_t i = 0; i < cfg.size(); ++i) {
      std::vector<std::string> sets{"closure.parameter_set=thesis", cfg[i].second};
      sets.insert(sets.end(), extra.begin(), extra.end());
      last[i] = run("tumbler", sets);
      cpu[i].push_back(last[i].cpu), wall[i].push_back(last[i].wall);
    }
  std::printf("| case | set | CPU s min / med / max | wall s min / med / max | IS | t_steady s | Newton | time path | series samples | Newton iters per grid |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (std::size_t i = 0; i < cfg.size(); ++i) {
    const Run& x = last[i];
    std::string it;
    for (long n : x.grid_iters) it += (it.empty() ? "" : " / ") + std::to_string(n);
    std::printf("| %s | `%s` | %s | %s | %.8f | %.3f | %s | %s | %zu | %s |\n", cfg[i].first.c_str(), cfg[i].second.c_str(),
                stats(cpu[i]).c_str(), stats(wall[i]).c_str(), x.IS, x.t_steady, x.newton ? "yes" : "no",
                x.time_path ? "yes" : "no", x.samples, it.c_str());
  }
  return 0;
}

// First time after which IS(t) stays within `band` (relative) of IS_root over the whole series;
// -1 if the last sample is outside.
double settle_over(const std::vector<double>& t, const std::vector<double>& IS, double IS_root, double band = 0.01) {
  double t_in = -1.0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (std::abs(IS[k] - IS_root) <= band * std::abs(IS_root)) {
      if (t_in < 0.0) t_in = t[k];
    } else {
      t_in = -1.0;
    }
  return t_in;
}

// `tsteady repeats horizon sets... [; sets...]`: for each case (sets separated by `;`), t_steady of
// the default run (the cheap estimate) against the settling time of long time integrations
// (numerics.t_end = horizon, IS(t) after every step) on 10 tubes and on the case grid, each
// measured against the Newton root of its own grid over the whole series.
struct LongSeries {
  std::vector<double> t, IS;
};
LongSeries long_series(const std::vector<std::string>& sets) {
  std::vector<Override> o;
  for (const auto& s : sets) o.push_back(parse_override(s));
  auto L = load_continuum_case(RawCase::from_file(resolve_case_path("tumbler")), o);
  const ContinuumResult r = run_continuum_case(*L);
  return {r.t, r.IS};
}
int tsteady_table(double horizon, const std::vector<std::string>& args) {
  std::vector<std::vector<std::string>> cases(1);
  for (const auto& a : args)
    if (a == ";") cases.emplace_back();
    else cases.back().push_back(a);
  std::printf("| case | estimate t_steady (s) | CPU (s) | 10 tubes over %.0f s | case grid over %.0f s | estimate / case grid - 1 |\n|---|---|---|---|---|---|\n",
              horizon, horizon);
  for (const auto& sets : cases) {
    const Run est = run("tumbler", sets);
    auto with = [&](std::vector<std::string> extra) {
      std::vector<std::string> s = sets;
      s.insert(s.end(), extra.begin(), extra.end());
      return s;
    };
    const Run root10 = run("tumbler", with({"numerics.cells_across=10", "numerics.grid_sequencing=false", "numerics.t_steady=none"}));
    const LongSeries s10 = long_series(with({"numerics.cells_across=10", "numerics.grid_sequencing=false",
                                             "numerics.t_end=" + std::to_string(horizon)}));
    const LongSeries sM = long_series(with({"numerics.grid_sequencing=false", "numerics.t_end=" + std::to_string(horizon)}));
    const double t10 = settle_over(s10.t, s10.IS, root10.IS), tM = settle_over(sM.t, sM.IS, est.IS);
    std::string label;
    for (const auto& x : sets) label += (label.empty() ? "" : " ") + x;
    std::printf("| `%s` | %.3f | %.4f | %.3f | %.3f | %+.1f %% |\n", label.c_str(), est.t_steady, est.cpu, t10, tM,
                100.0 * (est.t_steady / tM - 1.0));
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "speed_accuracy";
  const int repeats = argc > 2 ? std::max(3, std::atoi(argv[2])) : 5;
  if (argc > 4 && std::string(argv[3]) == "tsteady") return tsteady_table(std::atof(argv[4]), {argv + 5, argv + argc});
  if (argc > 3 && std::string(argv[3]) == "extremes") return extremes_table(repeats, {argv + 4, argv + argc});
  if (argc > 3 && std::string(argv[3]) == "one") {  // one configuration: --set overrides after `one`
    std::vector<std::string> sets(argv + 4, argv + argc);
    std::vector<double> cpu, wall;
    Run x;
    for (int k = 0; k < repeats; ++k) {
      x = run("tumbler", sets);
      cpu.push_back(x.cpu), wall.push_back(x.wall);
    }
    std::printf("CPU %s  wall %s  IS %.10f  t_steady %.4f  grid %zu (%zu unknowns)\n%s\n", stats(cpu).c_str(),
                stats(wall).c_str(), x.IS, x.t_steady, x.grid, x.unknowns, x.path.c_str());
    std::printf("final solve: %ld Newton, %ld GMRES iterations, %ld Jacobians, %ld residuals; series %zu samples\n",
                x.newton_iters, x.krylov_iters, x.jac_evals, x.residual_evals, x.samples);
    std::printf("time integration: %s\n", x.cvode.c_str());
    return 0;
  }
  if (argc > 3 && std::string(argv[3]) == "ab") {  // A/B alternated in one process: `ab setsA... / setsB...`
    std::vector<std::string> sa, sb;
    bool second = false;
    for (int k = 4; k < argc; ++k) {
      const std::string a = argv[k];
      if (a == "/") second = true;
      else (second ? sb : sa).push_back(a);
    }
    // A set "env:NAME=VALUE" sets an environment variable for that run (experiments).
    auto run_with = [&](const std::vector<std::string>& sets) {
      std::vector<std::string> plain, names;
      for (const auto& x : sets)
        if (x.rfind("env:", 0) == 0) {
          const auto eq = x.find('=');
          names.push_back(x.substr(4, eq - 4));
          setenv(names.back().c_str(), x.substr(eq + 1).c_str(), 1);
        } else {
          plain.push_back(x);
        }
      Run r = run("tumbler", plain);
      for (const auto& n : names) unsetenv(n.c_str());
      return r;
    };
    std::vector<double> ca, wa, cb, wb, ratio;
    Run a, b;
    for (int k = 0; k < repeats; ++k) {
      a = run_with(sa);
      b = run_with(sb);
      ca.push_back(a.cpu), wa.push_back(a.wall), cb.push_back(b.cpu), wb.push_back(b.wall), ratio.push_back(b.cpu / a.cpu);
    }
    std::printf("A CPU %s  wall %s  IS %.10f  t_steady %.4f  grid %zu\n  %s\n", stats(ca).c_str(), stats(wa).c_str(), a.IS,
                a.t_steady, a.grid, a.path.c_str());
    std::printf("B CPU %s  wall %s  IS %.10f  t_steady %.4f  grid %zu\n  %s\n", stats(cb).c_str(), stats(wb).c_str(), b.IS,
                b.t_steady, b.grid, b.path.c_str());
    std::printf("CPU ratio B/A %s; |IS_B - IS_A| %.2g\n", stats(ratio).c_str(), std::abs(b.IS - a.IS));
    return 0;
  }
  if (argc > 3 && std::string(argv[3]) == "series") {  // the IS(t) series behind t_steady, one line per sample
    std::vector<std::string> sets(argv + 4, argv + argc);
    std::vector<Override> o;
    for (const auto& s : sets) o.push_back(parse_override(s));
    auto L = load_continuum_case(RawCase::from_file(resolve_case_path("tumbler")), o);
    const ContinuumResult r = run_continuum_case(*L);
    std::printf("# IS_steady %.10f t_steady %.4f grid %zu series grid %zu\n", r.IS_steady, r.t_steady,
                L->problem->resolution(), r.t_steady_resolution);
    for (std::size_t k = 0; k < r.t.size(); ++k) std::printf("%.6f %.10f\n", r.t[k], r.IS[k]);
    return 0;
  }
  if (argc > 3 && std::string(argv[3]) == "decay") {  // the linearised decay against IS(t), on the case's grid
    std::vector<std::string> sets(argv + 4, argv + argc);
    sets.push_back("numerics.grid_sequencing=false");
    const Run x = run("tumbler", sets, true);
    std::printf("t_steady %.4f s on grid %zu; IS(t) approach over the second half of the series %.4f 1/s; %s\n",
                x.t_steady, x.grid, x.decay, x.decay_message.c_str());
    return 0;
  }
  // 1. A/B on the main job.
  std::vector<double> cpuA, wallA, cpuB, wallB;
  Run a, b;
  for (int k = 0; k < repeats; ++k) {
    a = run("tumbler", {"numerics.grid_sequencing=false"});
    b = run("tumbler", {});
    cpuA.push_back(a.cpu), wallA.push_back(a.wall), cpuB.push_back(b.cpu), wallB.push_back(b.wall);
  }
  std::vector<double> ratio;
  for (int k = 0; k < repeats; ++k) ratio.push_back(cpuB[k] / cpuA[k]);
  std::printf("main job, %d alternating runs each, min / median / max (s):\n", repeats);
  std::printf("  A old path    CPU %s  wall %s  IS %.10f\n", stats(cpuA).c_str(), stats(wallA).c_str(), a.IS);
  std::printf("  B sequencing  CPU %s  wall %s  IS %.10f\n", stats(cpuB).c_str(), stats(wallB).c_str(), b.IS);
  std::printf("  CPU ratio B/A %s\n", stats(ratio).c_str());
  std::printf("  t_steady A %.4f s, B %.4f s\n", a.t_steady, b.t_steady);
  if (argc > 3 && std::string(argv[3]) == "main") return 0;  // the A/B part alone

  // 2. Cost against error. Tumbler reference: extrapolation of 28/56/112 with their order.
  std::vector<std::pair<std::string, std::vector<std::string>>> tumbler_runs;
  for (int M : {14, 28, 56, 112}) tumbler_runs.push_back({"B grid " + std::to_string(M), {"numerics.cells_across=" + std::to_string(M)}});
  for (int M : {14, 28, 56})
    tumbler_runs.push_back({"A grid " + std::to_string(M), {"numerics.cells_across=" + std::to_string(M), "numerics.grid_sequencing=false"}});
  for (const char* acc : {"0.01", "0.003", "0.001", "0.0005"}) tumbler_runs.push_back({std::string("B accuracy ") + acc, {std::string("numerics.accuracy=") + acc}});
  for (int M : {14, 28, 56, 112, 224})
    tumbler_runs.push_back({"C grid " + std::to_string(M), {"numerics.cells_across=" + std::to_string(M), "numerics.t_steady=none"}});
  std::vector<std::pair<std::string, Run>> T;
  for (const auto& [label, sets] : tumbler_runs) {
    T.push_back({label, run("tumbler", sets)});
    std::fprintf(stderr, "%s: CPU %.3f s\n", label.c_str(), T.back().second.cpu);
  }
  const double I28 = T[1].second.IS, I56 = T[2].second.IS, I112 = T[3].second.IS;
  const double p = std::log2((I56 - I28) / (I112 - I56)), ref = I112 + (I112 - I56) / (std::pow(2.0, p) - 1.0);
  std::vector<std::pair<std::string, Run>> S;
  const double exact = shear_exact_IS();
  for (int n : {25, 50, 100, 200, 400, 800})
    S.push_back({"B cells " + std::to_string(n), run("shear_cell", {"numerics.cells=" + std::to_string(n)})});
  std::ofstream csv(out + ".csv");
  csv << "# tumbler reference IS " << ref << " (order " << p << " from grids 28/56/112); shear cell exact IS " << exact << "\n";
  csv << "geometry,run,grid,cpu_s,wall_s,IS,relative_error,path\n";
  PlotSeries tb{{}, {}, {0.1, 0.3, 0.7}, "tumbler, grid sequencing (M = 14..112)", true};
  PlotSeries ta{{}, {}, {0.7, 0.3, 0.1}, "tumbler, old path (warm-up; M = 14..56)", true};
  PlotSeries tacc{{}, {}, {0.2, 0.6, 0.2}, "tumbler, numerics.accuracy 1e-2..5e-4", true};
  PlotSeries tn{{}, {}, {0.1, 0.6, 0.8}, "tumbler, numerics.t_steady = none (M = 14..224)", true};
  PlotSeries sh{{}, {}, {0.5, 0.2, 0.6}, "shear cell (exact IS), 25..800 cells", true};
  PlotSeries def{{}, {}, {0.0, 0.0, 0.0}, "default main job (28 tubes)", true};
  for (const auto& [label, r] : T) {
    const double e = std::abs(r.IS - ref) / ref;
    csv << "tumbler," << label << "," << r.grid << "," << r.cpu << "," << r.wall << "," << r.IS << "," << e << ",\"" << r.path << "\"\n";
    PlotSeries& s = label[0] == 'A' ? ta : label[0] == 'C' ? tn : (label.find("accuracy") != std::string::npos ? tacc : tb);
    s.x.push_back(e), s.y.push_back(r.cpu);
  }
  def.x = {std::abs(b.IS - ref) / ref};
  std::vector<double> sorted = cpuB;
  std::sort(sorted.begin(), sorted.end());
  def.y = {sorted[sorted.size() / 2]};
  for (const auto& [label, r] : S) {
    const double e = std::abs(r.IS - exact) / exact;
    csv << "shear_cell," << label << "," << r.grid << "," << r.cpu << "," << r.wall << "," << r.IS << "," << e << ",\"" << r.path << "\"\n";
    sh.x.push_back(e), sh.y.push_back(r.cpu);
  }
  save_line_plot(out + ".png", {tb, ta, tacc, tn, sh, def}, "relative error of the steady IS", "CPU time of the solve (s)",
                 "segflow continuum: cost against accuracy", true, true);
  std::printf("tumbler reference IS %.6f (order %.2f); wrote %s.csv and %s.png\n", ref, p, out.c_str(), out.c_str());
  return 0;
}
