// segflow: thin command-line front end over the layer libraries (cmake/layers.cmake). Exit codes:
// 0 success, 2 bad usage or input, 3 numerical failure or an output that could not be written
// (disk full).
#include <iostream>

#include "cli/command.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  using namespace segflow;
  CLI::App app{"segflow " SEGFLOW_VERSION
               ": process-scale prediction of granular segregation (continuum advection-diffusion-segregation "
               "solver with pluggable closures, and a built-in DEM).\n\n"
               "Run a case:   segflow --case tumbler --model rheology\n"
               "More:         segflow <subcommand> --help",
               "segflow"};
  app.set_version_flag("--version", SEGFLOW_VERSION);
  cli::RunOptions top;
  cli::add_run_options(app, top, false);
  std::vector<std::pair<CLI::App*, std::function<int()>>> actions;
  for (auto& [name, cmd] : cli::Commands::instance().entries()) {
    CLI::App* sub = app.add_subcommand(name, cmd.description);
    actions.emplace_back(sub, cmd.setup(*sub));
  }
  app.require_subcommand(0, 1);
  try {
    app.parse(argc, argv);
    for (auto& [sub, action] : actions)
      if (sub->parsed()) return action();
    if (top.case_name.empty()) {
      std::cerr << app.help() << "\nsegflow: error: give --case NAME|PATH, or a subcommand\n";
      return 2;
    }
    return cli::run_continuum_case(top);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const InputError& e) {
    std::cerr << "segflow: error: " << e.what() << "\n";
    return 2;
  } catch (const NumericalError& e) {
    std::cerr << "segflow: numerical failure: " << e.what() << "\n";
    return 3;
  } catch (const OutputError& e) {
    std::cerr << "segflow: output failure: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "segflow: internal error: " << e.what() << "\n";
    return 1;
  }
}
