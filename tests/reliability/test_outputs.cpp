// Issue 17.2, 17.5, 17.6: a full disk, bad destinations, stray temporaries and mixed
// generations. Every run here must exit 2 or 3 (never 1 or a signal) and leave either a complete
// generation of outputs or nothing.
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <thread>

#include "tests/cli_run.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_file.hpp"

namespace segflow {
namespace {

namespace fs = std::filesystem;
using Strings = std::vector<std::string>;

// A pid that certainly belonged to a process that has exited.
long dead_pid() {
  const pid_t p = fork();
  if (p == 0) _exit(0);
  waitpid(p, nullptr, 0);
  return p;
}

std::string host_part() {  // the HOST in this process's temporary names
  const std::string n = temporary_path("x").filename().string();
  const auto a = n.find(".segflow-tmp-") + 13;
  return n.substr(a, n.rfind('-') - a);
}

class Outputs : public test::TempDirTest {};

TEST_F(Outputs, FullDiskExitsThreeAndLeavesNothing) {
  fs::create_directory(dir_ / "d");
  // 40 KiB per file: the tumbler's HDF5 output does not fit.
  const auto r = test::run_segflow("--case tumbler --model rheology --quiet --out d/x.h5", dir_, "trap '' XFSZ; ulimit -f 40;");
  EXPECT_EQ(r.signal, 0) << r.output;
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("disk full"), std::string::npos) << r.output;
  EXPECT_EQ(files(), Strings{"d"}) << r.output;
}

TEST_F(Outputs, FullDiskDuringTheDemCheckpointExitsThreeAndLeavesNothing) {
  // A 125-particle shear box: its checkpoint (about 45 kB) exceeds 40 kB, its output does not.
  const auto r = test::run_segflow("dem --case shear_box_bench_dem --quiet --threads 1 --set shear_box.n=5 "
                                   "--set shear_box.steps=50 --out o.h5 --checkpoint ck.h5",
                                   dir_, "trap '' XFSZ; ulimit -f 40;");
  EXPECT_EQ(r.signal, 0) << r.output;
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("ck.h5"), std::string::npos) << r.output;
  EXPECT_TRUE(files().empty()) << r.output;
}

TEST_F(Outputs, OutNamingAnExistingDirectoryIsRefusedBeforeTheRun) {
  fs::create_directory(dir_ / "d");
  // steady_solver = time with a long t_end would run for minutes of CPU if the check came after
  // the run (CPU time, not wall: the machine may be loaded).
  const auto r = test::run_segflow("--case tumbler --model rheology --quiet --out d --set numerics.steady_solver=time "
                                   "--set numerics.t_end=1e5",
                                   dir_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("existing directory"), std::string::npos) << r.output;
  EXPECT_LT(r.cpu_s, 20.0);
  EXPECT_EQ(files(), Strings{"d"});
}

TEST_F(Outputs, UnwritableDestinationIsRefusedBeforeTheRun) {
  // /proc refuses new files even to root, for whom access(2) says every directory is writable.
  const auto r = test::run_segflow("--case tumbler --model rheology --quiet --out /proc/segflow_x.h5 "
                                   "--set numerics.steady_solver=time --set numerics.t_end=1e5",
                                   dir_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("cannot create files in '/proc'"), std::string::npos) << r.output;
  EXPECT_EQ(test::run_segflow("--case tumbler --quiet --out no/such/dir/x.h5", dir_).status, 2);
  EXPECT_TRUE(files().empty());
}

TEST_F(Outputs, DemDestinationsAreCheckedBeforeTheRun) {
  fs::create_directory(dir_ / "d");
  auto r = test::run_segflow("dem --case impact --quiet --out d", dir_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("existing directory"), std::string::npos) << r.output;
  r = test::run_segflow("dem --case shear_box_bench_dem --quiet --out d/x.h5 --checkpoint /proc/ck.h5", dir_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--checkpoint"), std::string::npos) << r.output;
  EXPECT_EQ(files(), Strings{"d"});
}

// The scenes' own output keys too: refused at the key, before the shear (minutes at the default
// strain) or the compression starts.
TEST_F(Outputs, DemSceneOutputKeysAreCheckedBeforeTheRun) {
  fs::create_directory(dir_ / "d");
  auto r = test::run_segflow("dem --case shear_cell_dem --quiet --out x.h5 --set shear.series_csv='\"d\"'", dir_);
  double cpu_s = r.cpu_s;
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("shear.series_csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("existing directory"), std::string::npos) << r.output;
  r = test::run_segflow("dem --case shear_box_bench_dem --quiet --out x.h5 --set shear_box.lammps_data='\"/proc/x.data\"'",
                        dir_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("shear_box.lammps_data"), std::string::npos) << r.output;
  cpu_s += r.cpu_s;
  EXPECT_LT(cpu_s, 20.0);  // CPU time: the runs would take minutes of it
  EXPECT_EQ(files(), Strings{"d"});
}

TEST_F(Outputs, TemporaryNamesAreRecognisableAndOnlyDeadOnesAreRemoved) {
  const fs::path t = temporary_path(dir_ / "x.h5");
  EXPECT_EQ(t.parent_path(), dir_);
  EXPECT_EQ(t.filename().string().rfind(".x.h5.segflow-tmp-", 0), 0u) << t;
  EXPECT_TRUE(is_segflow_temporary(t.filename().string()));
  EXPECT_FALSE(is_segflow_temporary("x.h5"));
  const std::string host = host_part();
  const std::string dead = ".x.h5.segflow-tmp-" + host + "-" + std::to_string(dead_pid());
  const std::string live = ".y.h5.segflow-tmp-" + host + "-" + std::to_string(getppid());
  const std::string other_host = ".z.h5.segflow-tmp-otherhost-" + std::to_string(dead_pid());
  std::ofstream(dir_ / dead) << "partial";
  fs::create_directory(dir_ / (dead + "d"));  // not a well-formed pid: kept
  for (const auto& n : {live, other_host}) std::ofstream(dir_ / n) << "x";
  const std::string dead_dir = ".w.h5.segflow-tmp-" + host + "-" + std::to_string(dead_pid());
  fs::create_directories(dir_ / dead_dir / "inner");
  EXPECT_EQ(remove_stale_temporaries(dir_), 2);
  EXPECT_EQ(files(), (Strings{dead + "d", live, other_host}));
}

TEST_F(Outputs, KilledRunLeavesOnlyRecognisableTemporariesThatTheNextRunRemoves) {
  fs::create_directory(dir_ / "d");
  const std::string cmd = "cd '" + dir_.string() + "' && exec '" SEGFLOW_BINARY
                          "' --case tumbler --model rheology --quiet --out d/x.h5 --set numerics.steady_solver=time "
                          "--set numerics.t_end=1e5 >/dev/null 2>&1";
  const pid_t child = fork();
  if (child == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the run has made its staging directory, then kill it as a user would.
  bool staged = false;
  for (int i = 0; i < 600 && !staged; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (const auto& e : fs::directory_iterator(dir_ / "d")) staged |= is_segflow_temporary(e.path().filename().string());
  }
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  ASSERT_TRUE(staged);
  for (const auto& f : files()) {  // everything the killed run left is under a temporary name
    if (f == "d") continue;
    const fs::path p(f);
    EXPECT_TRUE(is_segflow_temporary(std::next(p.begin())->string())) << f;
  }
  const auto r = test::run_segflow("--case tumbler --model rheology --quiet --no-plots --out d/x.h5", dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(files(), (Strings{"d", "d/x.h5", "d/x.xdmf"}));
}

TEST_F(Outputs, ARunReplacesTheWholeEarlierGeneration) {
  fs::create_directory(dir_ / "d");
  auto r = test::run_segflow("--case tumbler --model rheology --quiet --out d/x.h5", dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(files(), (Strings{"d", "d/x.h5", "d/x.xdmf", "d/x_IS.png", "d/x_concentration.png"}));
  EXPECT_EQ(hdf5_root_attribute((dir_ / "d/x.h5").string(), "generation_files").value_or(""),
            "x.xdmf\nx_IS.png\nx_concentration.png\n");
  std::ofstream(dir_ / "d/x_mine.png") << "a user's file that no run wrote";
  // A second run without pictures: the first run's PNGs must not stay beside the new file.
  r = test::run_segflow("--case tumbler --model rheology --quiet --no-plots --out d/x.h5", dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(files(), (Strings{"d", "d/x.h5", "d/x.xdmf", "d/x_mine.png"}));
}

TEST_F(Outputs, DefaultOutputGoesIntoAFolderNamedAfterTheCase) {
  auto r = test::run_segflow("--case tumbler --model rheology --quiet --no-plots", dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(files(), (Strings{"tumbler_out", "tumbler_out/tumbler_rheology.h5", "tumbler_out/tumbler_rheology.xdmf"}));
  // A failed run leaves no empty default folder behind.
  r = test::run_segflow("--case shear_cell --quiet --set numerics.max_steps=10 --set numerics.t_end=1e6", dir_);
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "shear_cell_out"));
}

TEST_F(Outputs, DemDefaultOutputGoesIntoAFolderNamedAfterTheCase) {
  auto r = test::run_segflow("dem --case impact --quiet", dir_);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(files(), (Strings{"impact_out", "impact_out/impact_dem.h5"}));
  // Refused input leaves no empty default folder behind.
  fs::remove_all(dir_ / "impact_out");
  r = test::run_segflow("dem --case impact --quiet --set particle.d=-1", dir_);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(files().empty());
}

}  // namespace
}  // namespace segflow
