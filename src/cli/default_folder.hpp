// The default output folder of a run, `<case>_out/` in the current directory.
#pragma once
#include <filesystem>
#include <string>

#include "core/error.hpp"

namespace segflow::cli {

// The default output folder; removed again if the run fails before anything was written to it.
struct DefaultFolder {
  std::filesystem::path path;
  bool created = false;
  void create(const std::string& name) {
    path = name;
    std::error_code ec;
    created = std::filesystem::create_directory(path, ec);
    if (ec) throw InputError("cannot create the output folder '" + name + "': " + ec.message() + " (give --out)");
  }
  ~DefaultFolder() {
    std::error_code ec;
    if (created && std::filesystem::is_empty(path, ec)) std::filesystem::remove(path, ec);
  }
};

}  // namespace segflow::cli
