// Export -> LAMMPS -> measure, against segflow's own run of the same scene (issue 16 §2):
// - a small shear cell with the elastic Hertz + Walton-Braun law (the one pair granular
//   reproduces exactly, contact_translation.hpp), run by serial `lmp`: the imported mu_eff,
//   phi and z must equal segflow's within 3 % or 2 combined standard errors (batch means),
//   whichever is larger;
// - a small drum with the damped Hertz law (e = 0.5), run by serial `lmp` and measured by the
//   tumbler scene in replay mode: the steady IS on the same boxes within 2 combined standard
//   errors, the dynamic angle within 3 % or 2 SE;
// - the same decks run unchanged by `mpirun -n 2 lmp` (a short drum run, measured back).
// The statistical round trips run serially: on this 2-core CI box two oversubscribed ranks took
// 170 s of wall time (36 s CPU) for the shear cell that serial lmp runs in 9 s (3 s CPU); the
// validation scripts (validation/lammps) run the long comparisons on 2 ranks.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli_run.hpp"

namespace fs = std::filesystem;

namespace {

using segflow::test::CliResult;
using segflow::test::run_shell;
// The --json object (printed with indent 2: only its closing brace starts a line), without the
// warnings that stderr adds after it.
nlohmann::json json_of(const CliResult& r) {
  const std::size_t a = r.output.find('{'), b = r.output.find("\n}", a);
  return nlohmann::json::parse(r.output.substr(a, b == std::string::npos ? std::string::npos : b + 2 - a));
}

// ~500 free particles, 16 strains: about a minute for each code on one core.
const std::string kSets =
    " --set 'dem.normal_law=\"hertz\"' --set shear.length_x=6 --set shear.length_z=5 --set shear.depth=12"
    " --set shear.core_margin=2.5 --set shear.strain=16 --set shear.settle_strain=5 --set intruder.count=4"
    " --set intruder.fit_from_strain=5 --set intruder.window_strain=8";

// 300 particles in an R = 8 d drum, 2 revolutions at 30 RPM from a mixed start: ~10 s of CPU for
// each code.
const std::string kDrumSets =
    " --set tumbler.radius=8 --set tumbler.depth=3 --set tumbler.particles=300 --set tumbler.rpm=30"
    " --set tumbler.revolutions=2 --set tumbler.layer_from_revolution=0.5 --set tumbler.settle_time=0.3"
    " --set 'tumbler.initial=\"mixed\"' --set 'dem.normal_law=\"hertz_damped\"' --set contact.restitution=0.5";

}  // namespace

// A fresh directory per test, removed even when the test fails (was left in /tmp).
class LammpsRoundTrip : public segflow::test::TempDirTest {};

TEST_F(LammpsRoundTrip, ShearCellMatchesSegflowsOwnRun) {
  const fs::path& dir = dir_;
  const std::string seg = "'" SEGFLOW_BINARY "'";
  const CliResult own = run_shell(seg + " dem --case shear_cell_dem" + kSets + " --threads 1 --quiet --json --out '" +
                            (dir / "own.h5").string() + "'");
  ASSERT_EQ(own.status, 0) << own.output;
  const CliResult ex = run_shell(seg + " dem export --format lammps shear_cell_dem '" + dir.string() + "'" + kSets);
  ASSERT_EQ(ex.status, 0) << ex.output;
  const CliResult lmp = run_shell("cd '" + dir.string() + "' && " SEGFLOW_LMP " -in in.segflow -log log.lammps -screen none");
  ASSERT_EQ(lmp.status, 0) << lmp.output;
  const CliResult ms = run_shell(seg + " dem measure --lammps-dump '" + (dir / "dump.segflow").string() +
                           "' --case shear_cell_dem" + kSets + " --json --out '" + (dir / "lammps.h5").string() + "'");
  ASSERT_EQ(ms.status, 0) << ms.output;
  const auto a = json_of(own), b = json_of(ms);
  for (const char* k : {"mu_eff", "phi", "z"}) {
    const double x = a[k], y = b[k], sx = a[std::string(k) + "_se"], sy = b[std::string(k) + "_se"];
    ASSERT_TRUE(std::isfinite(x) && std::isfinite(y)) << k;
    const double tol = std::max(0.03 * std::abs(x), 2.0 * std::hypot(sx, sy));
    EXPECT_NEAR(y, x, tol) << k << ": segflow " << x << " +- " << sx << ", LAMMPS " << y << " +- " << sy;
  }
}

TEST_F(LammpsRoundTrip, DrumMatchesSegflowsOwnRun) {
  const fs::path& dir = dir_;
  const std::string seg = "'" SEGFLOW_BINARY "'";
  const CliResult own = run_shell(seg + " dem --case tumbler_dem" + kDrumSets + " --threads 1 --quiet --json --out '" +
                            (dir / "own.h5").string() + "'");
  ASSERT_EQ(own.status, 0) << own.output;
  const CliResult ex = run_shell(seg + " dem export --format lammps tumbler_dem '" + dir.string() + "'" + kDrumSets);
  ASSERT_EQ(ex.status, 0) << ex.output;
  const CliResult lmp = run_shell("cd '" + dir.string() + "' && " SEGFLOW_LMP " -in in.segflow -log log.lammps -screen none");
  ASSERT_EQ(lmp.status, 0) << lmp.output;
  const CliResult ms = run_shell(seg + " dem measure --lammps-dump '" + (dir / "dump.segflow").string() +
                           "' --case tumbler_dem" + kDrumSets + " --json --out '" + (dir / "lammps.h5").string() + "'");
  ASSERT_EQ(ms.status, 0) << ms.output;
  const auto a = json_of(own), b = json_of(ms);
  EXPECT_EQ(b["replayed_states"].get<long>(), 2 * 40 + 1);  // every frame, the settled bed first
  EXPECT_EQ(a["boxes"].get<long>(), b["boxes"].get<long>());
  for (const char* k : {"IS_steady", "dynamic_angle"}) {
    const double x = a[k], y = b[k], sx = a[std::string(k) + "_se"], sy = b[std::string(k) + "_se"];
    ASSERT_TRUE(std::isfinite(x) && std::isfinite(y) && std::isfinite(sx) && std::isfinite(sy)) << k;
    const double rel = std::string(k) == "IS_steady" ? 0.0 : 0.03;
    const double tol = std::max(rel * std::abs(x), 2.0 * std::hypot(sx, sy));
    EXPECT_NEAR(y, x, tol) << k << ": segflow " << x << " +- " << sx << ", LAMMPS " << y << " +- " << sy;
  }
}

TEST_F(LammpsRoundTrip, DrumDeckRunsUnchangedOnTwoRanks) {
  const fs::path& dir = dir_;
  const std::string seg = "'" SEGFLOW_BINARY "'";
  // 0.1 s of settling and a tenth of a revolution: 4 frames after the settled one.
  const std::string sets = kDrumSets + " --set tumbler.settle_time=0.1 --set tumbler.revolutions=0.1";
  const CliResult ex = run_shell(seg + " dem export --format lammps tumbler_dem '" + dir.string() + "'" + sets);
  ASSERT_EQ(ex.status, 0) << ex.output;
  const CliResult lmp = run_shell("cd '" + dir.string() + "' && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " SEGFLOW_MPIRUN
                            " -n 2 --oversubscribe " SEGFLOW_LMP " -in in.segflow -log log.lammps -screen none");
  ASSERT_EQ(lmp.status, 0) << lmp.output;
  const CliResult ms = run_shell(seg + " dem measure --lammps-dump '" + (dir / "dump.segflow").string() +
                           "' --case tumbler_dem" + sets + " --json --out '" + (dir / "lammps.h5").string() + "'");
  ASSERT_EQ(ms.status, 0) << ms.output;
  const auto b = json_of(ms);
  EXPECT_EQ(b["replayed_states"].get<long>(), 5);
  EXPECT_NEAR(b["revolutions"].get<double>(), 0.1, 1e-9);
}

TEST_F(LammpsRoundTrip, DumpOfAnotherCaseIsRejected) {
  const fs::path& dir = dir_;
  const std::string seg = "'" SEGFLOW_BINARY "'";
  // A dump with the right format but two atoms: not this case's scene; no output is written.
  const std::string dump = (dir / "other.dump").string();
  FILE* f = fopen(dump.c_str(), "w");
  fputs("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp ff pp\n0 1\n0 1\n0 1\n"
        "ITEM: ATOMS id type radius x y z vx vy vz fx fy fz\n1 1 0.0045 0.1 0.1 0.1 0 0 0 0 0 0\n"
        "2 1 0.0045 0.2 0.2 0.2 0 0 0 0 0 0\n", f);
  fclose(f);
  const CliResult ms = run_shell(seg + " dem measure --lammps-dump '" + dump + "' --case shear_cell_dem --out '" +
                           (dir / "x.h5").string() + "'");
  EXPECT_EQ(ms.status, 2) << ms.output;
  EXPECT_NE(ms.output.find(dump + ":4: 2 atoms"), std::string::npos) << ms.output;
  EXPECT_FALSE(fs::exists(dir / "x.h5"));
}
