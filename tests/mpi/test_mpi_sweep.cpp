// `mpirun -n 2 segflow sweep` writes the serial sweep's CSV: the same rows in the same order with
// bit-identical numbers (only the per-point wall-clock column, a timing, differs), the PNG once,
// and a point that fails on purpose is reported in its row without stalling the other rank.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/cli_run.hpp"
#include <vector>

namespace fs = std::filesystem;

namespace {

using segflow::test::CliResult;
using segflow::test::run_shell;

// CSV records (quoted fields may hold commas and newlines).
std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string s = ss.str();
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool quoted = false;
  for (char ch : s) {
    if (ch == '"') quoted = !quoted;
    if (!quoted && ch == ',') {
      rows.back().push_back(field);
      field.clear();
    } else if (!quoted && ch == '\n') {
      rows.back().push_back(field);
      field.clear();
      rows.emplace_back();
    } else {
      field += ch;
    }
  }
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

// Every field equal except the wall-clock column.
void expect_same_table(const fs::path& serial, const fs::path& mpi) {
  const auto a = read_csv(serial), b = read_csv(mpi);
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a[0], b[0]);  // header
  std::size_t wall = a[0].size();
  for (std::size_t k = 0; k < a[0].size(); ++k)
    if (a[0][k] == "wall_s") wall = k;
  ASSERT_LT(wall, a[0].size());
  for (std::size_t r = 1; r < a.size(); ++r) {
    ASSERT_EQ(a[r].size(), b[r].size()) << "row " << r;
    for (std::size_t k = 0; k < a[r].size(); ++k)
      if (k != wall) EXPECT_EQ(a[r][k], b[r][k]) << "row " << r << ", column " << a[0][k];
  }
}

class MpiSweep : public segflow::test::TempDirTest {
 protected:
  std::string serial(const std::string& args, const std::string& out) {
    return "cd '" + dir_.string() + "' && '" SEGFLOW_BINARY "' sweep " + args + " --jobs 1 --quiet --out " + out;
  }
  // Root in CI containers: OpenMPI refuses to start as root unless told so.
  std::string mpi(int ranks, const std::string& args, const std::string& out) {
    return "cd '" + dir_.string() + "' && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '" SEGFLOW_MPIRUN
           "' -n " + std::to_string(ranks) + " --oversubscribe '" SEGFLOW_BINARY "' sweep " + args + " --quiet --out " + out;
  }
};

// 12 shear-cell points (two lines of six along w_s) with costs that differ between points.
const std::string kGrid =
    "--case shear_cell --model constant --set numerics.cells=40 --vary flow.pressure=50,200 "
    "--vary closure.w_s=1e-5:1e-2:6:log";

TEST_F(MpiSweep, TwoRanksWriteTheSerialCsvOnce) {
  const CliResult s = run_shell(serial(kGrid, "serial.csv"));
  ASSERT_EQ(s.status, 0) << s.output;
  const CliResult m = run_shell(mpi(2, kGrid, "mpi.csv"));
  ASSERT_EQ(m.status, 0) << m.output;
  expect_same_table(dir_ / "serial.csv", dir_ / "mpi.csv");
  EXPECT_TRUE(fs::exists(dir_ / "mpi.png"));
  // One report (rank 0's), naming the ranks.
  std::size_t reports = 0;
  for (std::size_t at = 0; (at = m.output.find("sweep: ", at)) != std::string::npos; ++at) ++reports;
  EXPECT_EQ(reports, 1u) << m.output;
  EXPECT_NE(m.output.find("on 2 MPI ranks"), std::string::npos) << m.output;
}

// numerics.max_steps = 10 makes CVODE give up on that point (a NumericalError): its row says so,
// the rest equals the serial run, the exit status is 3 as in the serial sweep, and the job ends
// (the ctest timeout would catch a stalled rank).
TEST_F(MpiSweep, AFailingPointIsReportedInItsRowAndStallsNothing) {
  const std::string grid =
      "--case shear_cell --model constant --set numerics.cells=40 --set numerics.steady_solver=time "
      "--vary numerics.max_steps=500000,10 --vary closure.w_s=1e-4,1e-3,1e-2";
  const CliResult s = run_shell(serial(grid, "serial.csv"));
  ASSERT_EQ(s.status, 3) << s.output;
  const CliResult m = run_shell(mpi(2, grid, "mpi.csv"));
  ASSERT_EQ(m.status, 3) << m.output;
  expect_same_table(dir_ / "serial.csv", dir_ / "mpi.csv");
  const auto rows = read_csv(dir_ / "mpi.csv");
  std::size_t ok_col = 0;
  for (std::size_t k = 0; k < rows[0].size(); ++k)
    if (rows[0][k] == "ok") ok_col = k;
  int failed = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) failed += rows[r][ok_col] == "0";
  EXPECT_EQ(failed, 3);  // the three max_steps = 10 points
}

// A bad grid point is an input error: exit 2 (rank 0 reports; the others end cleanly), no CSV.
TEST_F(MpiSweep, BadPointIsAnInputErrorWithNoOutput) {
  const CliResult m = run_shell(mpi(2, "--case shear_cell --vary flow.pressure=78,-1", "bad.csv"));
  EXPECT_EQ(m.status, 2) << m.output;
  EXPECT_NE(m.output.find("flow.pressure"), std::string::npos) << m.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad.csv"));
}

}  // namespace
