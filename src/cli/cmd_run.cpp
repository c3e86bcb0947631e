// `segflow [run] --case NAME|PATH --model NAME ...`: run a continuum case.
#include <filesystem>
#include <iostream>

#include "cli/command.hpp"
#include "cli/default_folder.hpp"
#include "continuum/continuum_case.hpp"
#include "continuum/runner.hpp"
#include "core/case_paths.hpp"
#include "continuum/continuum_writer.hpp"
#include "io/output_generation.hpp"
#include "io/png_image.hpp"

namespace segflow::cli {

void add_run_options(CLI::App& app, RunOptions& o, bool case_required) {
  auto* c = app.add_option("--case", o.case_name, "case NAME (cases/NAME.toml) or PATH to a .toml file");
  if (case_required) c->required();
  app.add_option("--model", o.model, "segregation closure (overrides closure.model); see `segflow list models`");
  app.add_option("--set", o.sets, "override a case key: --set table.key=value (validated like the file)")->take_all();
  app.add_option("--out", o.out, "HDF5 output file (default: <case>_out/<case>_<model>.h5); PNG/XDMF sidecars go next to it");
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
  std::filesystem::path out = o.out;
  DefaultFolder folder;
  if (out.empty()) {  // default: a folder named after the case, in the current directory
    const std::string stem = std::filesystem::path(path).stem().string();
    folder.create(stem + "_out");
    out = folder.path / (stem + "_" + L->closure_name + ".h5");
  }
  // Every destination is checked (and the staging directory made) before the run.
  OutputGeneration gen(out);
  const ContinuumResult r = segflow::run_continuum_case(*L, !o.quiet && !o.json);
  write_continuum_h5(gen.staged_main(), *L, r);
  if (!o.no_plots) {
    const std::string stem = gen.staged_stem();
    write_continuum_pictures(stem, *L, r);
    save_line_plot(stem + "_IS.png", {{r.t, r.IS, {0.1, 0.3, 0.7}, "IS", false}}, "t (s)", "IS",
                   "intensity of segregation, " + L->geometry + " / " + L->closure_name);
  }
  gen.commit();
  if (o.json) std::cout << continuum_summary_json(*L, r, out.string()).dump(2) << "\n";
  else std::cout << continuum_summary_text(*L, r, out.string());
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
