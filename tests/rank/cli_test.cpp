// `segflow rank` through the built binary: a user CSV plus the stored DEM reference in, the
// ranking CSV, points CSV (read back), JSON and PNG out; bad input exits 2 and writes nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "models/rank_table.hpp"
#include "tests/cli_run.hpp"

namespace segflow {
namespace {

namespace fs = std::filesystem;

using test::CliResult;

class RankCli : public test::TempDirTest {
 protected:
  std::string slurp(const std::string& name) {
    std::ifstream f(dir_ / name, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }
};

const std::string kTable =
    "label,IS,drum_diameter_m,rpm,fill,rho1_kg_m3,rho2_kg_m3,d1_m,d2_m,theta_deg,theta_s_deg\n"
    "a,0.40,0.15,4,0.5,2500,7900,0.003,0.003,28,24\n"
    "b,0.33,0.15,8,0.5,2500,7900,0.003,0.003,28,24\n"
    "c,0.36,0.15,12,0.5,2500,7900,0.003,0.003,28,24\n"
    "d,0.20,0.15,16,0.5,2500,3900,0.003,0.003,28,24\n";

TEST_F(RankCli, WritesRankingPointsJsonAndPngFromCsvAndDemReference) {
  const std::string csv = write("exp.csv", kTable);
  const std::string dem = std::string(SEGFLOW_SOURCE_DIR) + "/validation/tumbler_dem/dem_reference.json";
  const std::string out = (dir_ / "r").string();
  const CliResult r = test::run_segflow("rank " + csv + " " + dem + " --out " + out + " --bootstrap 500");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("the DEM drum has no baffle"), std::string::npos) << r.output;
  // PNG signature.
  const std::string png = slurp("r.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // Ranking CSV: header and one row per registered closure, ranked ones first with rank 1 on top.
  const std::string ranking = slurp("r.csv");
  EXPECT_EQ(ranking.substr(0, ranking.find('\n')),
            "rank,closure,n,r_s,abs_r_s,se_bootstrap,p_value,p_exact,p_first,r_s_printed_form,r_s_mid_layer,note");
  EXPECT_EQ(ranking.substr(ranking.find('\n') + 1, 2), "1,");
  // Points CSV reads back as input: 5 points, the DEM one converted from its case and summary.
  const auto pts = read_rank_table((dir_ / "r_points.csv").string());
  ASSERT_EQ(pts.size(), 5u);
  const RankPoint& p = pts[4];
  EXPECT_DOUBLE_EQ(p.drum_diameter, 2.0 * 14.0 * 0.003);  // tumbler.radius = 14 d
  EXPECT_DOUBLE_EQ(p.rpm, 16.0);
  EXPECT_DOUBLE_EQ(p.rho2, 7900.0);
  EXPECT_NEAR(p.IS, 0.3748131037506123, 1e-15);
  EXPECT_NEAR(p.IS_se, 0.0008477147720589454, 1e-15);
  EXPECT_NEAR(p.shear_rate, 12.726439518465211, 1e-12);
  EXPECT_NEAR(p.theta_deg, 26.472000061433707, 1e-12);
  // JSON: the same ranking, every point with its f/f_crit per closure.
  const auto j = nlohmann::json::parse(slurp("r.json"));
  EXPECT_EQ(j["points"].size(), 5u);
  EXPECT_TRUE(j["points"][0]["f_over_f_crit"].contains("drag"));
  EXPECT_EQ(j["closures"][0]["rank"], 1);
}

TEST_F(RankCli, ConvertsSweepCsvAndContinuumJsonOfTheSameCase) {
  // A 3-point RPM sweep of cases/tumbler.toml and one `segflow --json` run of its 6 RPM point (8
  // tubes across, so the runs take a second), ranked together.
  // The runs and `rank` both use the default parameter set (dem-fit), so rank's mid-layer
  // f/f_crit must match the run's own; with `--parameter-set thesis` it comes out 0.26 of it.
  const std::string set = " --set numerics.cells_across=8";
  const std::string sw = (dir_ / "sw.csv").string(), js = (dir_ / "j6.json").string();
  ASSERT_EQ(test::run_segflow("sweep --case tumbler --vary flow.rpm=6,12,18" + set +
                              " --jobs 1 --quiet --no-plots --out " + sw)
                .status,
            0);
  const CliResult j = test::run_segflow("--case tumbler --set flow.rpm=6" + set + " --json --quiet --no-plots --out " +
                                        (dir_ / "j6.h5").string() + " > " + js);
  ASSERT_EQ(j.status, 0) << j.output;
  const CliResult r =
      test::run_segflow("rank " + sw + " " + js + " --case tumbler" + set + " --out " + (dir_ / "r").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto pts = read_rank_table((dir_ / "r_points.csv").string());
  ASSERT_EQ(pts.size(), 4u);
  const RankPoint &row6 = pts[0], &json6 = pts[3];
  for (const RankPoint* p : {&row6, &json6}) {
    EXPECT_DOUBLE_EQ(p->rpm, 6.0);
    EXPECT_DOUBLE_EQ(p->drum_diameter, 0.15);
    EXPECT_DOUBLE_EQ(p->rho2, 7900.0);
    EXPECT_NEAR(p->shear_rate, 21.490175524245515, 1e-9);  // Eq. 3-3 at 28/24 deg, as in ranking_test
    EXPECT_EQ(p->run_closure, "rheology");
  }
  EXPECT_DOUBLE_EQ(pts[2].rpm, 18.0);
  EXPECT_NEAR(row6.IS, json6.IS, 1e-9);  // the sweep CSV carries 10 significant digits
  EXPECT_DOUBLE_EQ(row6.run_f_ratio, json6.run_f_ratio);
  // rank's mid-layer f/f_crit (w_s at y = -delta0/2, x = 0) against the run's own (its grid face
  // nearest there): within the face offset, < 1 %.
  const auto jr = nlohmann::json::parse(slurp("r.json"));
  const double mid = jr["points"][3]["f_over_f_crit"]["rheology"]["mid_layer"].get<double>();
  EXPECT_NEAR(mid / json6.run_f_ratio, 1.0, 1e-2);
}

TEST_F(RankCli, BadInputExits2NamingFileLineAndWritesNothing) {
  std::string bad = kTable;
  bad.replace(bad.find("0.33,0.15,8"), 11, "0.33,0.15,-8");
  const std::string csv = write("bad.csv", bad);
  const CliResult r = test::run_segflow("rank " + csv + " --out " + (dir_ / "r").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(csv + ":3:13: 'rpm': value -8 is not allowed; expected 0 < rpm < 1e4"), std::string::npos)
      << r.output;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}), 1);  // only bad.csv
  // A sweep CSV without its case; a JSON that is no segflow output; too few points.
  const std::string sweep = write("s.csv", "flow.rpm,Froude,Peclet,ok,IS_steady\n6,0.001,10,1,0.3\n");
  EXPECT_EQ(test::run_segflow("rank " + sweep + " --out " + (dir_ / "r").string()).status, 2);
  const CliResult j = test::run_segflow("rank " + write("x.json", "{\"a\": 1}") + " --out " + (dir_ / "r").string());
  EXPECT_EQ(j.status, 2);
  EXPECT_NE(j.output.find("x.json: neither a `segflow --json` continuum summary"), std::string::npos) << j.output;
  const CliResult few = test::run_segflow("rank " + write("few.csv", kTable.substr(0, kTable.find("c,0.36"))) +
                                          " --out " + (dir_ / "r").string());
  EXPECT_EQ(few.status, 2);
  EXPECT_NE(few.output.find("2 measured point(s); a Spearman ranking needs at least 3"), std::string::npos)
      << few.output;
  const CliResult set =
      test::run_segflow("rank " + write("ok.csv", kTable) + " --parameter-set nosuch --out " + (dir_ / "r").string());
  EXPECT_EQ(set.status, 2);
  EXPECT_NE(set.output.find("unknown parameter set 'nosuch'; allowed: dem-fit, thesis"), std::string::npos)
      << set.output;
  EXPECT_FALSE(fs::exists(dir_ / "r.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "r.png"));
}

}  // namespace
}  // namespace segflow
