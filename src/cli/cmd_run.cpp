// `segflow [run] --case NAME|PATH --model NAME ...`: run a continuum case.
#include <filesystem>
#include <iostream>

#include "cli/command.hpp"
#include "continuum/continuum_case.hpp"
#include "continuum/runner.hpp"
#include "core/case_paths.hpp"
#include "continuum/continuum_writer.hpp"
#include "io/png_image.hpp"

namespace segflow::cli {

void add_run_options(CLI::App& app, RunOptions& o, bool case_required) {
  auto* c = app.add_option("--case", o.case_name, "case NAME (cases/NAME.toml) or PATH to a .toml file");
  if (case_required) c->required();
  app.add_option("--model", o.model, "segregation closure (overrides closure.model); see `segflow list models`");
  app.add_option("--set", o.sets, "override a case key: --set table.key=value (validated like the file)")->take_all();
  app.add_option("--out", o.out, "HDF5 output file (default: <case>_<model>.h5); PNG/XDMF sidecars go next to it");
  app.add_flag("--json", o.json, "print one JSON summary object on stdout instead of the text summary");
  app.add_flag("--quiet", o.quiet, "no progress bar");
  app.add_flag("--no-plots", o.no_plots, "do not write PNG pictures");
}

int run_continuum_case(const RunOptions& o) {
  const std::string path = resolve_case_path(o.case_name);
  std::vector<Override> overrides;
  for (const auto& s : o.sets) overrides.push_back(parse_override(s));
  if (!o.model.empty()) overrides.push_back({"closure.model", o.model});
  auto L = load_continuum_case(RawCase::from_file(path), overrides);
  std::string out = o.out;
  if (out.empty()) out = std::filesystem::path(path).stem().string() + "_" + L->closure_name + ".h5";
  // Fail on an unwritable destination before spending time on the run.
  const auto dir = std::filesystem::absolute(out).parent_path();
  if (!std::filesystem::is_directory(dir))
    throw InputError("output directory '" + dir.string() + "' (from --out) does not exist");
  const ContinuumResult r = run_continuum(*L->problem, L->numerics, !o.quiet && !o.json);
  write_continuum_h5(out, *L, r);
  if (!o.no_plots) {
    const auto stem = (std::filesystem::path(out).parent_path() / std::filesystem::path(out).stem()).string();
    write_continuum_pictures(stem, *L, r);
    save_line_plot(stem + "_IS.png", {{r.t, r.IS, {0.1, 0.3, 0.7}, "IS", false}}, "t (s)", "IS",
                   "intensity of segregation, " + L->geometry + " / " + L->closure_name);
  }
  if (o.json) std::cout << continuum_summary_json(*L, r, out).dump(2) << "\n";
  else std::cout << continuum_summary_text(*L, r, out);
  return 0;
}

namespace {
RunOptions run_opts;
const Commands::Registration run_cmd({"run", "run a continuum case (same as `segflow --case ...`)",
                                      [](CLI::App& sub) -> std::function<int()> {
                                        add_run_options(sub, run_opts, true);
                                        return [] { return run_continuum_case(run_opts); };
                                      }});
}  // namespace

}  // namespace segflow::cli
