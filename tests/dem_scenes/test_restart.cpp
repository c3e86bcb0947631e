// Restart of the time-stepped DEM scenes (issue 17 item 7): a run stopped with a checkpoint and
// continued with --restart (here on a different thread count) gives the bits of a run that never
// stopped, including what accumulates over the run: every sample series, the steady-window
// profiles, the intruder tracks, IS(t), the layer sums. Stops fall off the sampling grid on
// purpose, and one falls inside the shear cell's compaction phase.
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/case.hpp"
#include "dem/dem_case.hpp"
#include "dem/scene.hpp"
#include "io/hdf5_file.hpp"

namespace {

using namespace segflow;

std::string tmp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("segflow_restart_" + std::to_string(getpid()) + "_" + name))
      .string();
}

nlohmann::json run(const std::string& case_file, std::vector<std::string> sets, int threads,
                   const std::string& restart, const std::string& checkpoint) {
  omp_set_num_threads(threads);
  RawCase raw = RawCase::from_file(std::string(SEGFLOW_CASES_DIR) + "/" + case_file);
  std::vector<Override> ov;
  for (const auto& s : sets) ov.push_back(parse_override(s));
  raw.apply(ov);
  const Case c = dem::load_dem_case(raw);
  Hdf5File h5(tmp("out.h5"));
  dem::SceneContext ctx;
  ctx.progress = false;
  ctx.restart_from = restart;
  ctx.checkpoint_to = checkpoint;
  nlohmann::json j = dem::SceneRegistry::instance().get(c.str("scene.kind")).run(c, ctx, h5);
  omp_set_num_threads(1);
  j.erase("wall_time");
  j.erase("neighbour");  // skin and rebuild count: a restart rebuilds the list (same physics bits)
  return j;
}

std::vector<std::string> with(std::vector<std::string> base, const std::string& extra) {
  base.push_back(extra);
  return base;
}

}  // namespace

TEST(SceneRestart, ShearCellContinuesBitForBitThroughCompactionAndShear) {
  const std::vector<std::string> cell = {"shear.settle_strain=0.3", "shear.compress_strain=1",
                                         "intruder.fit_from_strain=1", "intruder.window_strain=1"};
  const auto straight = run("shear_cell_dem.toml", with(cell, "shear.strain=3"), 1, "", "");
  const std::string ck1 = tmp("sc1.h5"), ck2 = tmp("sc2.h5");
  const auto a = run("shear_cell_dem.toml", with(cell, "shear.strain=0.5"), 2, "", ck1);  // still compacting
  const auto& ce = a.at("compaction_end");
  ASSERT_TRUE(ce.is_null() || std::isnan(ce.get<double>()))
      << "the first stop must fall inside the compaction phase";
  run("shear_cell_dem.toml", with(cell, "shear.strain=2.03"), 1, ck1, ck2);
  const auto b = run("shear_cell_dem.toml", with(cell, "shear.strain=3"), 2, ck2, "");
  EXPECT_EQ(b.dump(), straight.dump());
  std::filesystem::remove(ck1);
  std::filesystem::remove(ck2);
}

// With a baffle (4 phase bins) and the layer averaged from the start, so that the layer sums and
// the phase averages accumulate on both sides of the stop.
TEST(SceneRestart, TumblerContinuesBitForBit) {
  const std::vector<std::string> drum = {"tumbler.particles=300", "tumbler.radius=8", "tumbler.settle_time=0.05",
                                         "stiffness.factor=1e-3", "tumbler.layer_from_revolution=0",
                                         "tumbler.baffle=true", "tumbler.phase_bins=4"};
  const auto straight = run("tumbler_dem.toml", with(drum, "tumbler.revolutions=0.1"), 1, "", "");
  const std::string ck = tmp("tb.h5");
  run("tumbler_dem.toml", with(drum, "tumbler.revolutions=0.063"), 2, "", ck);
  const auto b = run("tumbler_dem.toml", with(drum, "tumbler.revolutions=0.1"), 1, ck, "");
  EXPECT_EQ(b.dump(), straight.dump());
  EXPECT_GT(straight.at("IS_final").get<double>(), 0.0);
  double phase_samples = 0;  // samples binned by phase over the whole run: all of them
  for (const auto& n : straight.at("phase").at("samples")) phase_samples += n.get<double>();
  EXPECT_GE(phase_samples, 4.0);
  std::filesystem::remove(ck);
}

// A checkpoint of one scene is refused by another, with the reason.
TEST(SceneRestart, CheckpointOfAnotherSceneIsRefused) {
  const std::string ck = tmp("x.h5");
  run("tumbler_dem.toml", {"tumbler.particles=300", "tumbler.radius=8", "tumbler.settle_time=0.01",
                           "tumbler.revolutions=0.01", "stiffness.factor=1e-3"}, 1, "", ck);
  EXPECT_THROW(run("shear_cell_dem.toml", {"shear.strain=1", "shear.settle_strain=0.3"}, 1, ck, ""), std::exception);
  std::filesystem::remove(ck);
}
