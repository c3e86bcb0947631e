// The MPI sweep benchmark as a figure (issue 16 §1): points/s against ranks as measured by
// bench_sweep.sh (median, with min and max), and what a 1000-point sweep of such points needs:
// at the measured rates, and on idle cores at the measured CPU time per point (ideal scaling:
// the MPI layer adds < 0.1 s of CPU per run, NOTES.md). Reads the summary CSV bench_sweep.sh
// writes; writes <out>_rate.png and <out>_1000.png.
// Run: ./build/validation/mpi/bench_plot validation/mpi/bench_sweep.csv validation/mpi/bench_sweep
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/png_image.hpp"

using namespace segflow;

namespace {
struct Row {
  double ranks = 0, points = 0, wmin = 0, wmed = 0, wmax = 0, cmin = 0, cmax = 0;
};

std::vector<Row> read_rows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    Row r;
    if (s >> r.ranks >> r.points >> r.wmin >> r.wmed >> r.wmax >> r.cmin >> r.cmax) rows.push_back(r);
  }
  if (rows.empty()) throw std::runtime_error(path + ": no rows");
  return rows;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: bench_plot BENCH.csv OUT_PREFIX\n");
    return 2;
  }
  const std::vector<Row> rows = read_rows(argv[1]);
  PlotSeries med{{}, {}, {0.8, 0.1, 0.1}, "measured median", true};
  PlotSeries lo{{}, {}, {0.6, 0.6, 0.6}, "slowest", true}, hi{{}, {}, {0.6, 0.6, 0.6}, "fastest", true};
  double cpu_per_point = 1e300;  // the cheapest row's mean CPU per point (1 rank: no MPI layer)
  for (const Row& r : rows) {
    med.x.push_back(r.ranks);
    med.y.push_back(r.points / r.wmed);
    lo.x.push_back(r.ranks);
    lo.y.push_back(r.points / r.wmax);
    hi.x.push_back(r.ranks);
    hi.y.push_back(r.points / r.wmin);
    cpu_per_point = std::min(cpu_per_point, 0.5 * (r.cmin + r.cmax) / r.points);
  }
  PlotSeries ideal{{}, {}, {0.1, 0.3, 0.8}, "idle: K / CPU per point", false};
  PlotSeries need_meas{{}, {}, {0.8, 0.1, 0.1}, "measured rates", true};
  PlotSeries need_ideal{{}, {}, {0.1, 0.3, 0.8}, "idle, ideal", false};
  for (double k : {1.0, 2.0, 4.0, 8.0, 16.0}) {
    ideal.x.push_back(k);
    ideal.y.push_back(k / cpu_per_point);
    need_ideal.x.push_back(k);
    need_ideal.y.push_back(1000.0 * cpu_per_point / k / 60.0);
  }
  for (std::size_t i = 0; i < med.x.size(); ++i) {
    need_meas.x.push_back(med.x[i]);
    need_meas.y.push_back(1000.0 / med.y[i] / 60.0);
  }
  const std::string out = argv[2];
  save_line_plot(out + "_rate.png", {ideal, med, lo, hi}, "MPI ranks", "points / s",
                 "segflow sweep, 16 tumbler points: throughput against ranks", true, true);
  save_line_plot(out + "_1000.png", {need_ideal, need_meas}, "MPI ranks", "minutes for 1000 points",
                 "a 1000-point sweep of such points", true, true);
  std::printf("CPU per point %.3f s; 1000 points: %.1f min at %.3f points/s (%g ranks, measured), "
              "%.1f min on one idle core, %.2f min on 16\n",
              cpu_per_point, need_meas.y.back(), med.y.back(), med.x.back(), need_ideal.y.front(), need_ideal.y.back());
  return 0;
}
