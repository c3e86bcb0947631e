// Input and output of `segflow fit`: the CSV reader and its errors (file:line, column), the
// reader of `segflow dem` shear-cell HDF5 files (the scene's layout, written here with the same
// writer) and its errors (file, dataset), and the CLI end to end (exit 2 on bad input).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/case.hpp"
#include "core/error.hpp"
#include "io/hdf5_file.hpp"
#include "models/rheology_fit.hpp"
#include "models/rheology_functions.hpp"
#include "tests/cli_run.hpp"

namespace segflow {
namespace {

namespace fs = std::filesystem;

class FitIo : public test::TempDirTest {
 protected:
  std::string expect_input_error(const std::string& path) {
    try {
      read_rheology_csv(path);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << path << " was accepted";
    return "";
  }
};

TEST_F(FitIo, CsvColumnsByHeaderMissingValuesAndComments) {
  const std::string p = write("a.csv",
                              "# DEM points\n"
                              "I, z, z_err, phi, mu_eff\n"
                              "0.1, 3.0, 0.1, 0.58, 0.3\n"
                              "\n"
                              "0.2, 2.5, 0.1, , 0.35\n"
                              "0.4, nan, , 0.55, 0.4\n");
  const RheologyData d = read_rheology_csv(p);
  ASSERT_EQ(d.points.size(), 3u);
  EXPECT_EQ(d.points[1].source, p + ":5");
  EXPECT_EQ(d.points[0].z, 3.0);
  EXPECT_EQ(d.points[0].z_err, 0.1);
  EXPECT_TRUE(std::isnan(d.points[1].phi));
  EXPECT_TRUE(std::isnan(d.points[2].z));
  EXPECT_TRUE(std::isnan(d.points[0].T_bar));
  ASSERT_EQ(d.warnings.size(), 1u);
  EXPECT_NE(d.warnings[0].find("mu_eff"), std::string::npos);
}

TEST_F(FitIo, CsvErrorsNameFileLineAndColumn) {
  EXPECT_NE(expect_input_error((dir_ / "none.csv").string()).find("cannot open"), std::string::npos);
  EXPECT_NE(expect_input_error(write("e.csv", "")).find("empty file"), std::string::npos);
  EXPECT_NE(expect_input_error(write("h.csv", "I,z\n")).find("no data rows"), std::string::npos);
  EXPECT_NE(expect_input_error(write("noi.csv", "phi,z\n0.5,2\n")).find("noi.csv:1: the header has no column 'I'"),
            std::string::npos);
  EXPECT_NE(expect_input_error(write("num.csv", "I,z\n0.1,2\n0.2,abc\n")).find("num.csv:3: column 'z': 'abc'"),
            std::string::npos);
  EXPECT_NE(expect_input_error(write("cnt.csv", "I,z\n0.1,2,3\n")).find("cnt.csv:2: 3 fields, expected 2"),
            std::string::npos);
  EXPECT_NE(expect_input_error(write("err.csv", "I,z_err\n0.1,2\n")).find("'z_err' without its value column 'z'"),
            std::string::npos);
  EXPECT_NE(expect_input_error(write("dup.csv", "I,z,z\n0.1,2,2\n")).find("appears twice"), std::string::npos);
  EXPECT_NE(expect_input_error(write("emptyI.csv", "I,z\n,2\n")).find("emptyI.csv:2: column 'I' is empty"),
            std::string::npos);
}

// The layout of src/dem/scenes/shear_cell.cpp: root attributes `scene` and `case` (the
// resolved TOML), steady_mean / steady_se on /shear_cell/series/<name>, mean / se on
// /shear_cell/intruders/slopes.
struct DemRun {
  double phi = 0.57, phi_se = 0.002, z = 3.1, z_se = 0.05, T = 0.004, T_se = 2e-4;
  double gd = 14.0, gd_se = 0.2, P = 117.0, P_se = 1.5, ws = -0.012, ws_se = 0.001;
  double rho_intr = 2600.0;
  std::string scene = "shear_cell";
  bool with_temperature = true;
  double phi_mean_override = NAN;
};

void write_dem(const std::string& path, const DemRun& r) {
  Hdf5File h(path);
  h.attr("/", "scene", r.scene);
  h.attr("/", "case",
         "[scene]\nkind = \"shear_cell\"\n[particle]\nd = 0.009\n[material]\nrho = 1300.0\n[intruder]\ncount = 8\n"
         "d_ratio = 1.0\nrho = " +
             std::to_string(r.rho_intr) + "\n[shear]\ng = 9.81\n");
  auto series = [&](const std::string& n, double m, double se) {
    const std::string obj = "/shear_cell/series/" + n;
    h.write(obj, {m, m}, "-", n);
    h.attr(obj, "steady_mean", m);
    h.attr(obj, "steady_se", se);
  };
  series("phi", std::isnan(r.phi_mean_override) ? r.phi : r.phi_mean_override, r.phi_se);
  series("z", r.z, r.z_se);
  series("z_nonrattler", r.z + 1, r.z_se);
  if (r.with_temperature) series("temperature", r.T, r.T_se);
  series("shear_rate", r.gd, r.gd_se);
  series("pressure_core", r.P, r.P_se);
  h.write("/shear_cell/intruders/slopes", {r.ws, r.ws}, "m/s", "slopes");
  h.attr("/shear_cell/intruders/slopes", "mean", r.ws);
  h.attr("/shear_cell/intruders/slopes", "se", r.ws_se);
  h.commit();
}

TEST_F(FitIo, DemHdf5StateFromSteadyWindowMeans) {
  const std::string p = (dir_ / "run.h5").string();
  const DemRun r;
  write_dem(p, r);
  const RheologyData d = read_shear_cell_hdf5({p});
  ASSERT_EQ(d.points.size(), 1u);
  const RheologyPoint& q = d.points[0];
  const double I = r.gd * 0.009 * std::sqrt(1300.0 / r.P);
  EXPECT_NEAR(q.I, I, 1e-14 * I);
  EXPECT_NEAR(q.I_err, I * std::hypot(r.gd_se / r.gd, 0.5 * r.P_se / r.P), 1e-14);
  EXPECT_EQ(q.phi, r.phi);
  EXPECT_EQ(q.phi_err, r.phi_se);
  EXPECT_EQ(q.z, r.z);
  const double Tb = r.T / std::pow(0.009 * r.gd, 2);
  EXPECT_NEAR(q.T_bar, Tb, 1e-14 * Tb);
  EXPECT_NEAR(q.T_bar_err, Tb * std::hypot(r.T_se / r.T, 2 * r.gd_se / r.gd), 1e-14 * Tb);
  EXPECT_EQ(q.w_s, 0.012);  // |dy/dt|: the heavy intruders sink
  EXPECT_EQ(q.w_s_err, r.ws_se);
  EXPECT_EQ(q.rho_ratio, 2.0);
  EXPECT_EQ(q.d, 0.009);
  EXPECT_TRUE(d.warnings.empty());
  DemReadOptions o;
  o.z_series = "z_nonrattler";
  EXPECT_EQ(read_shear_cell_hdf5({p}, o).points[0].z, r.z + 1);
  // Rising heavy intruders are reported.
  DemRun up = r;
  up.ws = 0.01;
  write_dem(p, up);
  ASSERT_EQ(read_shear_cell_hdf5({p}).warnings.size(), 1u);
}

std::string dem_error(const std::vector<std::string>& paths) {
  try {
    read_shear_cell_hdf5(paths);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

TEST_F(FitIo, DemHdf5ErrorsNameFileAndDataset) {
  const std::string good = (dir_ / "good.h5").string();
  write_dem(good, {});
  EXPECT_NE(dem_error({good, (dir_ / "missing.h5").string()}).find("missing.h5: no such file"), std::string::npos);
  EXPECT_NE(dem_error({write("text.h5", "not hdf5")}).find("text.h5: not an HDF5 file"), std::string::npos);
  DemRun r;
  r.scene = "tumbler";
  write_dem((dir_ / "tumbler.h5").string(), r);
  EXPECT_NE(dem_error({(dir_ / "tumbler.h5").string()}).find("is 'tumbler', expected 'shear_cell'"), std::string::npos);
  r = {};
  r.with_temperature = false;
  write_dem((dir_ / "noT.h5").string(), r);
  EXPECT_NE(dem_error({(dir_ / "noT.h5").string()}).find("noT.h5: dataset /shear_cell/series/temperature is missing"),
            std::string::npos);
  r = {};
  r.phi_mean_override = NAN;
  r.phi_se = 0.0;
  write_dem((dir_ / "se0.h5").string(), r);
  EXPECT_NE(dem_error({(dir_ / "se0.h5").string()}).find("/shear_cell/series/phi steady_se = 0"), std::string::npos);
}

// --- the CLI ---------------------------------------------------------------------------------

using test::CliResult;

TEST_F(FitIo, CliWritesTableJsonAndPlot) {
  // Exact z, phi, T from known values: the table must carry them back.
  std::string csv = "I,z,z_err,phi,phi_err,T_bar,T_bar_err\n";
  ParamValues truth;
  truth.set("z_c", 2.7);
  truth.set("a_low", 0.3);
  truth.set("a_high", 1.15);
  truth.set("phi_max", 0.61);
  truth.set("b", 0.17);
  truth.set("T0", 0.8);
  truth.set("n_T", 0.9);
  const RheologyFunctions rf(truth);
  for (double I : {0.08, 0.15, 0.25, 0.4, 0.6, 0.9, 1.2}) {
    char line[256];
    std::snprintf(line, sizeof line, "%.17g,%.17g,0.05,%.17g,0.003,%.17g,0.01\n", I, rf.z(I), rf.phi(I), rf.T_bar(I));
    csv += line;
  }
  const std::string in = write("pts.csv", csv);
  const std::string prefix = (dir_ / "out").string();
  const CliResult r = test::run_segflow("fit --csv " + in + " --out " + prefix + " --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_NEAR(j["rheology"]["z_c"].get<double>(), 2.7, 1e-9);
  EXPECT_NEAR(j["rheology"]["n_T"].get<double>(), 0.9, 1e-9);
  EXPECT_EQ(j["fits"]["z"]["points"], 7);
  EXPECT_TRUE(fs::exists(prefix + ".png"));
  EXPECT_TRUE(fs::exists(prefix + ".json"));
  // The TOML file is a valid [rheology] table that a case accepts.
  const RawCase raw = RawCase::from_file(prefix + ".toml");
  ParamValues got;
  for (const auto& [k, e] : raw.entries())
    if (k.rfind("rheology.", 0) == 0) got.set(k.substr(9), std::get<double>(e.value));
  const ParamValues resolved = resolve_params(rheology_param_specs(), got, "rheology");
  EXPECT_NEAR(resolved["b"], 0.17, 1e-7);  // the table carries 8 significant digits
  EXPECT_NEAR(resolved["a_high"], 1.15, 1e-7);
  EXPECT_EQ(got.all().size(), rheology_param_specs().size());
  // --fit restricts, --set fixes.
  const CliResult z =
      test::run_segflow("fit --csv " + in + " --out " + prefix + " --fit z --set a_high=1 --json --no-plot");
  ASSERT_EQ(z.status, 0) << z.output;
  const auto jz = nlohmann::json::parse(z.output);
  EXPECT_FALSE(jz["fits"].contains("phi"));
  EXPECT_EQ(jz["rheology"]["a_high"], 1.0);
}

TEST_F(FitIo, CliRejectsBadInputWithStatus2) {
  const std::string bad = write("bad.csv", "I,z\n0.1,2\n0.2,x\n");
  CliResult r = test::run_segflow("fit --csv " + bad + " --out " + (dir_ / "o").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("bad.csv:3: column 'z'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "o.toml"));
  r = test::run_segflow("fit --csv " + write("two.csv", "I,z\n0.1,2\n0.7,1\n") + " --out " + (dir_ / "o").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("need at least 3"), std::string::npos) << r.output;
  r = test::run_segflow("fit --dem " + (dir_ / "nothere.h5").string() + " --out " + (dir_ / "o").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("nothere.h5: no such file"), std::string::npos) << r.output;
  r = test::run_segflow("fit --out " + (dir_ / "o").string());
  EXPECT_EQ(r.status, 2);
  r = test::run_segflow("fit --csv " + bad + " --fit q");
  EXPECT_EQ(r.status, 2);
  r = test::run_segflow("fit --csv " + bad + " --set zz=1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("unknown name 'zz'"), std::string::npos) << r.output;
}

TEST_F(FitIo, CliFitsDemFiles) {
  // Three synthetic runs on an exact T_bar law: the fit through the HDF5 reader recovers it.
  std::vector<std::string> files;
  const double d = 0.009, P = 117.0, T0 = 0.8, n = 0.9;
  for (double gd : {4.0, 12.0, 30.0}) {
    DemRun r;
    r.gd = gd;
    r.P = P;
    const double I = gd * d * std::sqrt(1300.0 / P);
    r.T = T0 * std::pow(I, -n) * std::pow(d * gd, 2);
    r.T_se = 0.02 * r.T;
    files.push_back((dir_ / ("r" + std::to_string(static_cast<int>(gd)) + ".h5")).string());
    write_dem(files.back(), r);
  }
  std::string args = "fit --fit T --json --no-plot --out " + (dir_ / "dem").string() + " --dem";
  for (const auto& f : files) args += " " + f;
  const CliResult r = test::run_segflow(args);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_NEAR(j["rheology"]["T0"].get<double>(), T0, 1e-9);
  EXPECT_NEAR(j["rheology"]["n_T"].get<double>(), n, 1e-9);
}

// The reader on a real (short) shear-cell run: it must reproduce the scene's own JSON summary,
// so a change of the scene's HDF5 layout or definitions fails here.
TEST_F(FitIo, ReadsARealShearCellRunLikeTheSceneSummary) {
  const std::string h5 = (dir_ / "real.h5").string();
  const CliResult r = test::run_segflow(
      "dem --case " + std::string(SEGFLOW_CASES_DIR) + "/shear_cell_dem.toml --quiet --threads 1 --json --out " + h5 +
          " --set stiffness.factor=1e-4 shear.length_x=6 shear.length_z=5 shear.depth=12 "
          "shear.core_margin=3 shear.wall_velocity=2.0 shear.strain=9 shear.settle_strain=4 "
          "intruder.fit_from_strain=3 intruder.min_fit_strain=0.5",
      test::Stderr::dropped);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  const RheologyData d = read_shear_cell_hdf5({h5});
  ASSERT_EQ(d.points.size(), 1u);
  const RheologyPoint& p = d.points[0];
  EXPECT_NEAR(p.I, j["inertia_number"].get<double>(), 1e-12 * p.I);
  EXPECT_NEAR(p.I_err, j["inertia_number_se"].get<double>(), 1e-12 * p.I);
  EXPECT_NEAR(p.phi, j["phi"].get<double>(), 1e-14);
  EXPECT_NEAR(p.phi_err, j["phi_se"].get<double>(), 1e-14);
  EXPECT_NEAR(p.z, j["z"].get<double>(), 1e-14);
  EXPECT_NEAR(p.z_err, j["z_se"].get<double>(), 1e-14);
  EXPECT_NEAR(p.T_bar, j["temperature_scaled"].get<double>(), 1e-12 * p.T_bar);
  EXPECT_EQ(p.rho_ratio, j["density_ratio"].get<double>());
  if (j["segregation_velocity_se"].is_number()) {
    EXPECT_NEAR(p.w_s, std::abs(j["segregation_velocity"].get<double>()), 1e-15);
  }
}

}  // namespace
}  // namespace segflow
