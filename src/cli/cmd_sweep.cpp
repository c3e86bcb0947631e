// `segflow sweep --case C --vary key=a:b:n [--vary key2=... ...]`: scale-up and sensitivity studies,
// on threads, or over MPI ranks when started by mpirun (src/parallel/mpi_sweep.hpp).
#include <filesystem>
#include <iostream>
#include <map>

#include "cli/command.hpp"
#include "continuum/sweep.hpp"
#include "core/case_paths.hpp"
#include "io/atomic_file.hpp"
#include "io/png_image.hpp"
#include "parallel/mpi_sweep.hpp"

namespace segflow::cli {
namespace {

std::string case_name, model, out, scale;
std::vector<std::string> sets, varies;
int jobs = 2;
CLI::Option* jobs_opt = nullptr;
bool quiet = false, no_plots = false, scale_boxes = false;

// At most this many keys: RPM x fill x baffle length needs three; a fourth still plots legibly.
constexpr std::size_t kMaxAxes = 4;

// One curve of IS (steady or period mean) against the first key per combination of the others.
void write_plot(const parallel::SweepTable& t, const std::string& path) {
  const auto& axes = t.axes;
  std::map<std::string, PlotSeries> curves;
  const std::string key = t.periodic ? "IS_period_mean" : "IS_steady", is = sweep_is_label(t.periodic);
  for (std::size_t k = 0; k < t.ok.size(); ++k) {
    if (!t.ok[k]) continue;
    const auto v = t.values(k);
    std::string label;
    for (std::size_t ax = 1; ax < axes.size(); ++ax) label += (ax > 1 ? ", " : "") + axes[ax].key + " = " + v[ax];
    if (axes.size() == 1) label = scale.empty() ? key : key + ", " + scale + " scale-up";
    auto& c = curves[label];
    c.label = label;
    c.x.push_back(std::stod(v[0]));
    c.y.push_back(t.IS[k]);
  }
  std::vector<PlotSeries> series;
  int k = 0;
  for (auto& [_, c] : curves) {
    c.colour = colour_map(curves.size() == 1 ? 1.0 : static_cast<double>(k++) / (curves.size() - 1));
    if (c.colour[0] > 0.9 && c.colour[1] > 0.9) c.colour = {0.3, 0.3, 0.3};  // white is invisible
    c.markers = false;
    series.push_back(c);
  }
  const std::string png = (std::filesystem::path(out).parent_path() / std::filesystem::path(out).stem()).string() + ".png";
  save_line_plot(png, series, axes[0].key, is, is + ", " + std::filesystem::path(path).stem().string());
}

int sweep() {
  const std::string path = resolve_case_path(case_name);
  std::vector<Override> base;
  for (const auto& s : sets) base.push_back(parse_override(s));
  if (!model.empty()) base.push_back({"closure.model", model});
  std::vector<SweepAxis> axes;
  for (const auto& v : varies) axes.push_back(parse_sweep_axis(v));
  if (axes.empty() || axes.size() > kMaxAxes)
    throw InputError("segflow sweep: give one to " + std::to_string(kMaxAxes) + " --vary options, got " +
                     std::to_string(axes.size()));
  if (out.empty()) out = std::filesystem::path(path).stem().string() + "_sweep.csv";
  const auto dir = std::filesystem::absolute(out).parent_path();
  if (!std::filesystem::is_directory(dir)) throw InputError("output directory '" + dir.string() + "' does not exist");
  const ScaleRule rule{scale, scale_boxes};
  // Under mpirun every rank runs units of the grid, one thread each unless --jobs says otherwise.
  const parallel::SweepTable t =
      parallel::launched_by_mpi()
          ? parallel::run_sweep_mpi(path, base, axes, rule, jobs_opt->count() ? jobs : 1, !quiet)
          : parallel::table_of(run_sweep(path, base, axes, jobs, !quiet, rule));
  if (!t.root) return 0;  // rank 0 writes, reports and sets the exit status
  write_text_atomically(out, t.csv);  // a full disk is exit 3 and leaves no file
  if (!no_plots) write_plot(t, path);
  std::cout << "sweep: " << t.ok.size() << " runs (" << t.failed << " failed) in " << t.wall_s << " s";
  if (parallel::launched_by_mpi()) std::cout << " on " << t.ranks << " MPI ranks (" << t.units << " work units)";
  std::cout << " -> " << out << "\n" << t.csv;
  return t.failed ? 3 : 0;
}

const Commands::Registration reg({"sweep", "run a case over a grid of one to four keys (e.g. RPM x fill x baffle length) and tabulate steady (or period-mean) IS",
                                  [](CLI::App& sub) -> std::function<int()> {
                                    sub.add_option("--case", case_name, "case NAME or PATH")->required();
                                    sub.add_option("--model", model, "closure (overrides closure.model)");
                                    sub.add_option("--vary", varies, "key=from:to:n[:log] or key=v1,v2,... (one to four; the last varies fastest)")
                                        ->required()->take_all();
                                    sub.add_option("--set", sets, "fixed override: table.key=value")->take_all();
                                    sub.add_option("--scale", scale,
                                                   "drum scale-up rule with --vary geometry.diameter=...: flow.rpm = N_ref "
                                                   "(D_ref/D)^k from the case's D_ref, N_ref; froude (k = 1/2, constant "
                                                   "omega^2 R/g), tip-speed (k = 1), rpm (k = 0)")
                                        ->check(CLI::IsMember({"froude", "tip-speed", "rpm"}));
                                    sub.add_flag("--scale-boxes", scale_boxes,
                                                 "with --scale: output.box_size grows with D too (similar IS boxes, the "
                                                 "same box count); default: the case's box size (a sampler of fixed size)");
                                    sub.add_option("--out", out, "CSV file (default <case>_sweep.csv); a PNG goes next to it");
                                    jobs_opt = sub.add_option("--jobs", jobs, "runs in parallel (threads; under mpirun: per rank, default 1)")->check(CLI::Range(1, 256));
                                    sub.add_flag("--quiet", quiet, "no progress bar");
                                    sub.add_flag("--no-plots", no_plots, "no PNG");
                                    return sweep;
                                  }});

}  // namespace
}  // namespace segflow::cli
