// LAMMPS dump reader: a well-formed dump round-trips; a truncated, malformed or inconsistent one
// is an InputError naming the file and the line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "dem/lammps/dump_reader.hpp"
#include "tests/cli_run.hpp"

namespace fs = std::filesystem;
using namespace segflow;
using namespace segflow::dem::lammps;

namespace {

const char* kFrame0 =
    "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS pp ff pp\n0 1\n-0.5 2\n0 3\n"
    "ITEM: ATOMS id type radius x y z vx vy vz fx fy fz omegax omegay omegaz\n"
    "2 1 0.005 0.2 0.3 0.4 1 2 3 4 5 6 7 8 9\n"
    "1 2 0.006 0.1 0.2 0.3 -1 -2 -3 -4 -5 -6 -7 -8 -9\n"
    "3 4 0.004 0.5 0.6 0.7 0 0 0 0 0 0 0 0 0\n";
const char* kFrame1 =
    "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS pp ff pp\n0 1\n-0.5 2\n0 3\n"
    "ITEM: ATOMS id type radius x y z vx vy vz fx fy fz omegax omegay omegaz\n"
    "1 2 0.006 0.1 0.2 0.3 -1 -2 -3 -4 -5 -6 -7 -8 -9\n"
    "3 4 0.004 0.5 0.6 0.7 0 0 0 0 0 0 0 0 0\n"
    "2 1 0.005 0.2 0.3 0.4 1 2 3 4 5 6 7 8 9\n";

class DumpReader : public segflow::test::TempDirTest {
 protected:
  // The error message of reading `text`, which must start with "<file>:<line>:".
  std::string error_of(const std::string& text, long line) {
    const std::string p = write("bad.dump", text);
    try {
      read_lammps_dump(p);
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(p + ":" + std::to_string(line) + ":", 0), 0u) << m;
      return m;
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return "";
  }
};

}  // namespace

TEST_F(DumpReader, ReadsFramesSortedById) {
  const auto fr = read_lammps_dump(write("ok.dump", std::string(kFrame0) + kFrame1));
  ASSERT_EQ(fr.size(), 2u);
  EXPECT_EQ(fr[1].timestep, 100);
  EXPECT_EQ(fr[0].id, (std::vector<long>{1, 2, 3}));
  EXPECT_EQ(fr[0].type, (std::vector<int>{2, 1, 4}));
  EXPECT_DOUBLE_EQ(fr[0].radius[0], 0.006);
  EXPECT_DOUBLE_EQ(fr[0].x[1].z, 0.4);
  EXPECT_DOUBLE_EQ(fr[0].v[0].y, -2.0);
  EXPECT_DOUBLE_EQ(fr[0].f[1].z, 6.0);
  EXPECT_DOUBLE_EQ(fr[0].omega[0].x, -7.0);
  EXPECT_TRUE(fr[0].periodic[0] && !fr[0].periodic[1] && fr[0].periodic[2]);
  EXPECT_DOUBLE_EQ(fr[0].lo.y, -0.5);
  // Two files in time order are one series; out of order is an error naming the second file.
  const auto a = write("a.dump", kFrame0), b = write("b.dump", kFrame1);
  EXPECT_EQ(read_lammps_dumps({a, b}).size(), 2u);
  EXPECT_THROW(read_lammps_dumps({b, a}), InputError);
}

TEST_F(DumpReader, TruncatedDumpNamesTheLine) {
  std::string t = kFrame0;
  t = t.substr(0, t.rfind("3 4 0.004"));  // last atom line missing
  EXPECT_NE(error_of(t, 12).find("truncated"), std::string::npos);
  // Cut inside a line: the atom line has too few values.
  std::string u = kFrame0;
  u = u.substr(0, u.size() - 10);
  EXPECT_NE(error_of(u, 12).find("values per atom"), std::string::npos);
  EXPECT_NE(error_of("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n", 4).find("number of atoms"), std::string::npos);
}

TEST_F(DumpReader, MalformedDumpNamesTheLineAndWhat) {
  std::string s = kFrame0;
  s.replace(s.find("0.2 0.3 0.4"), 3, "0.x");
  EXPECT_NE(error_of(s, 10).find("'0.x' is not a number"), std::string::npos);
  std::string nocol = kFrame0;
  nocol.replace(nocol.find(" radius"), 7, "");
  EXPECT_NE(error_of(nocol, 9).find("lack 'radius'"), std::string::npos);
  std::string tri = kFrame0;
  tri.replace(tri.find("BOX BOUNDS pp"), 13, "BOX BOUNDS xy xz yz pp");
  EXPECT_NE(error_of(tri, 5).find("orthogonal"), std::string::npos);
  EXPECT_NE(error_of(std::string("ITEM: TIMESTEPS\n"), 1).find("ITEM: TIMESTEP"), std::string::npos);
  std::string dup = kFrame0;
  dup.replace(dup.find("3 4 0.004"), 1, "2");
  EXPECT_NE(error_of(dup, 12).find("appears twice"), std::string::npos);
  // A later frame with an earlier timestep.
  std::string back = std::string(kFrame1) + kFrame0;
  EXPECT_NE(error_of(back, 24).find("does not follow"), std::string::npos);
  EXPECT_NE(error_of("", 1).find("no frames"), std::string::npos);
}
