// Subcommands register themselves, one file each (src/cli/cmd_*.cpp). `setup` declares the
// subcommand's options on its CLI11 App and returns the action to run once parsing succeeded.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/registry.hpp"

namespace segflow::cli {

struct Command {
  std::string name;
  std::string description;
  std::function<std::function<int()>(CLI::App& sub)> setup;
};

using Commands = NamedRegistry<Command>;

// Options shared by `segflow --case ...` and `segflow run --case ...`.
struct RunOptions {
  std::string case_name;
  std::string model;
  std::vector<std::string> sets;
  std::string out;
  bool json = false;
  bool quiet = false;
  bool no_plots = false;
};
void add_run_options(CLI::App& app, RunOptions& o, bool case_required);
int run_continuum_case(const RunOptions& o);

}  // namespace segflow::cli
