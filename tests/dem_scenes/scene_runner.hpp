// Runs a DEM scene from a case file plus overrides, as `segflow dem` would, single-threaded, and
// returns its JSON summary (the HDF5 output goes to a temporary file that is never committed).
#pragma once
#include <omp.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/case.hpp"
#include "dem/dem_case.hpp"
#include "dem/scene.hpp"
#include "io/hdf5_file.hpp"

namespace segflow::test {

inline nlohmann::json run_scene(const std::string& case_file, const std::vector<std::string>& sets) {
  omp_set_num_threads(1);
  RawCase raw = RawCase::from_file(std::string(SEGFLOW_CASES_DIR) + "/" + case_file);
  std::vector<Override> ov;
  for (const auto& s : sets) ov.push_back(parse_override(s));
  raw.apply(ov);
  const Case c = dem::load_dem_case(raw);
  const auto path = std::filesystem::temp_directory_path() / ("segflow_scene_test_" + std::to_string(getpid()) + ".h5");
  Hdf5File h5(path.string());
  dem::SceneContext ctx;
  ctx.progress = false;
  nlohmann::json j = dem::SceneRegistry::instance().get(c.str("scene.kind")).run(c, ctx, h5);
  std::printf("%s\n", j.dump().c_str());
  return j;
}

}  // namespace segflow::test
