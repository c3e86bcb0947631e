// The DEM case layer: cases/impact.toml through the schema and the scene registry, as
// `segflow dem --case impact` runs it, and bad input reported with position, key and range.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <ctime>
#include <filesystem>

#include "dem/dem_case.hpp"
#include "dem/impact.hpp"
#include "dem/scene.hpp"

using namespace segflow;

namespace {
nlohmann::json run_case(const std::string& text_or_file, bool file, const std::vector<Override>& o = {}) {
  RawCase raw = file ? RawCase::from_file(text_or_file) : RawCase::from_string(text_or_file, "test.toml");
  raw.apply(o);
  const Case c = dem::load_dem_case(raw);
  // One file per process: ctest -j and other clones run these tests at the same time.
  const auto out = (std::filesystem::temp_directory_path() / ("segflow_dem_case_" + std::to_string(::getpid()) + ".h5")).string();
  Hdf5File h5(out);
  auto j = dem::SceneRegistry::instance().get(c.str("scene.kind")).run(c, {false, "", ""}, h5);
  h5.commit();
  std::filesystem::remove(out);
  return j;
}
}  // namespace

// The shipped case gives every key the issue lists; its restitution matches Thornton's closed form
// (2 %, as in test_impact) and the yield velocity is the closed form for Al on a rigid wall.
TEST(DemCase, ImpactCaseReportsTheListedKeys) {
  const auto j = run_case(SEGFLOW_SOURCE_CASES_DIR "/impact.toml", true,
                          {{"impact.angle", "70"}, {"impact.velocity", "3"}});
  for (const char* k : {"restitution_normal", "restitution_tangential", "spin_out", "contact_time",
                        "max_overlap", "peak_force", "yield_velocity"})
    ASSERT_TRUE(j.contains(k) && j[k].is_number()) << k;
  const double Es = 7.0e10 / (1 - 0.33 * 0.33), R = 0.005;
  const double m = 4.0 / 3.0 * M_PI * R * R * R * 2700.0;
  const double Vy = dem::thornton_yield_velocity(Es, 1.0e9, R, m);
  EXPECT_NEAR(j["yield_velocity"].get<double>() / Vy, 1.0, 1e-12);
  const double vn = 3.0 * std::cos(70.0 * M_PI / 180.0);
  const double e = dem::thornton_restitution(Vy / vn);
  EXPECT_NEAR(j["restitution_normal"].get<double>() / e, 1.0, 0.02);
  EXPECT_GT(j["spin_out"].get<double>(), 0.0);
}

// Out-of-range values name file:line:column, the key and the allowed range.
TEST(DemCase, BadInputNamesPositionKeyAndRange) {
  const std::string text = "[scene]\nkind = \"impact\"\n[impact]\nangle = 95.0\n";
  try {
    run_case(text, false);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("test.toml:4:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("impact.angle"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[0, 89]"), std::string::npos) << msg;
  }
  EXPECT_THROW(run_case("[scene]\nkind = \"impact\"\n[material]\nwet = true\n", false), InputError);
  EXPECT_THROW(run_case("[scene]\nkind = \"nope\"\n", false), InputError);
}

// Issue 17 item 4: values that used to pass validation and fail inside the run without a file
// position are refused when the case is loaded (what `segflow check` does), naming key and line.
TEST(DemCase, DegenerateSizesAndUndersizedPeriodicBoxesAreRefusedAtValidation) {
  auto load = [](const std::vector<std::string>& sets) {
    RawCase raw = RawCase::from_file(std::string(SEGFLOW_SOURCE_CASES_DIR) + "/shear_cell_dem.toml");
    std::vector<Override> ov;
    for (const auto& s : sets) ov.push_back(parse_override(s));
    raw.apply(ov);
    return dem::load_dem_case(raw);
  };
  auto message = [&](const std::vector<std::string>& sets) -> std::string {
    try {
      load(sets);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string tiny = message({"particle.d=5e-324"});
  EXPECT_NE(tiny.find("particle.d"), std::string::npos) << tiny;
  const std::string box = message({"intruder.d_ratio=4", "shear.length_x=20", "shear.length_z=3"});
  EXPECT_NE(box.find("shear.length_z"), std::string::npos) << box;
  EXPECT_NE(box.find("<command line>"), std::string::npos) << box;  // where the value was set
  EXPECT_NO_THROW(load({}));
}

// Issue 17 item 3: a tiny shear_box.compress_speed used to run into a 10^7-step guard; it is
// refused before the compression starts (exit 2 from the CLI), with the speed that would do.
TEST(DemCase, ShearBoxCompressionTooSlowIsRefusedQuickly) {
  const std::clock_t t0 = std::clock();  // CPU time: wall time also grows with the machine's load
  try {
    run_case(std::string(SEGFLOW_SOURCE_CASES_DIR) + "/shear_box_bench_dem.toml", true,
             {parse_override("shear_box.compress_speed=1e-9"), parse_override("shear_box.n=6")});
    ADD_FAILURE() << "not refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shear_box.compress_speed"), std::string::npos) << e.what();
  }
  EXPECT_LT(static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC, 10.0);
}
