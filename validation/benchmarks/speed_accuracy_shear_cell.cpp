// Speed-accuracy trade of the continuum solver on the one problem with an exact answer: the
// steady logistic profile D c' = w c (1 - c) in the shear cell (Pe = wH/D = 20, c0 = 0.3).
// For each (cells, rtol) it prints the L1 error of the profile, the error of the binned IS and
// the wall time as a ratio to the cheapest run measured in the same invocation.
// Run: ./build/validation/benchmarks/speed_accuracy_shear_cell [out.csv]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "continuum/continuum_case.hpp"
#include "measure/intensity.hpp"
#include "continuum/runner.hpp"

using namespace segflow;

namespace {
const double H = 0.135, w = 1e-3, D = w * H / 20.0, c0 = 0.3;

double F(double y, double k, double y0) {  // antiderivative of the logistic
  const double z = k * (y - y0);
  return (z > 0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z))) / k;
}
}  // namespace

int main(int argc, char** argv) {
  const double k = w / D;
  double lo = -10 * H, hi = 11 * H, y0 = 0;
  for (int it = 0; it < 200; ++it) {
    y0 = 0.5 * (lo + hi);
    ((F(H, k, y0) - F(0, k, y0)) / H > c0 ? lo : hi) = y0;
  }
  std::vector<double> boxes(20);
  for (int b = 0; b < 20; ++b) boxes[b] = (F((b + 1) * H / 20, k, y0) - F(b * H / 20, k, y0)) / (H / 20);
  const double IS_exact = intensity_of_segregation(boxes).IS;
  const char* text = "[geometry]\nkind = \"shear_cell\"\nheight = 0.135\n[closure]\nmodel = \"constant\"\n[diffusion]\nmodel = \"constant\"\n";
  char wbuf[32], dbuf[32];
  std::snprintf(wbuf, sizeof wbuf, "%.17g", w);
  std::snprintf(dbuf, sizeof dbuf, "%.17g", D);
  std::string csv = "cells,rtol,L1_error,IS_error_rel,wall_s,wall_ratio,steps,rhs_evals,jac_evals\n";
  double base = 0;
  std::printf("%6s %8s %12s %12s %10s %8s %7s\n", "cells", "rtol", "L1 error", "IS rel err", "wall (s)", "ratio", "steps");
  for (long cells : {25, 50, 100, 200, 400, 800, 1600})
    for (double rtol : {1e-4, 1e-6, 1e-8}) {
      char r[32], a[32], st[32];
      std::snprintf(r, sizeof r, "%g", rtol);
      std::snprintf(a, sizeof a, "%g", rtol * 1e-3);
      std::snprintf(st, sizeof st, "%g", std::max(rtol, 1e-8));
      std::vector<Override> o = {{"closure.w_s", wbuf}, {"diffusion.D", dbuf}, {"mixture.c0", "0.3"},
                                 {"numerics.cells", std::to_string(cells)}, {"numerics.rtol", r},
                                 {"numerics.atol", a}, {"output.boxes", "20"},
                                 {"numerics.steady_tol", st}};
      const auto t0 = std::chrono::steady_clock::now();
      auto L = load_continuum_case(RawCase::from_string(text, "speed_accuracy"), o);
      const auto res = run_continuum(*L->problem, L->numerics);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (base == 0) base = wall;
      double l1 = 0;
      const double dy = H / cells;
      for (long i = 0; i < cells; ++i)
        l1 += std::abs(res.c_final[i] - (F((i + 1) * dy, k, y0) - F(i * dy, k, y0)) / dy) * dy / H;
      const double is_err = std::abs(res.IS_steady - IS_exact) / IS_exact;
      std::printf("%6ld %8.0e %12.3e %12.3e %10.4f %8.1f %7ld\n", cells, rtol, l1, is_err, wall, wall / base, res.stats.steps);
      char line[256];
      std::snprintf(line, sizeof line, "%ld,%g,%.6e,%.6e,%.6f,%.3f,%ld,%ld,%ld\n", cells, rtol, l1, is_err, wall, wall / base,
                    res.stats.steps, res.stats.rhs_evals, res.stats.jac_evals);
      csv += line;
    }
  if (argc > 1) std::ofstream(argv[1]) << csv;
  return 0;
}
