#include "dem/lammps/dump_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "core/error.hpp"

namespace segflow::dem::lammps {
namespace {

class LineSource {
 public:
  explicit LineSource(const std::string& path) : path_(path), in_(path) {
    if (!in_) throw InputError(path + ": cannot open the LAMMPS dump");
  }
  bool next(std::string& s) {
    if (!std::getline(in_, s)) return false;
    ++line_;
    if (!s.empty() && s.back() == '\r') s.pop_back();
    return true;
  }
  // The next line, which must exist (a dump cut short names the line it expected).
  std::string need(const std::string& what) {
    std::string s;
    if (!next(s)) fail(line_ + 1, "file ends where " + what + " was expected (truncated dump?)");
    return s;
  }
  [[noreturn]] void fail(long line, const std::string& what) const {
    throw InputError(path_ + ":" + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void fail(const std::string& what) const { fail(line_, what); }
  long line() const { return line_; }

 private:
  std::string path_;
  std::ifstream in_;
  long line_ = 0;
};

std::vector<std::string> words(const std::string& s) {
  std::istringstream is(s);
  std::vector<std::string> w;
  for (std::string t; is >> t;) w.push_back(t);
  return w;
}

double number(const LineSource& src, const std::string& w, const std::string& what) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(w.c_str(), &end);
  if (w.empty() || *end != '\0' || errno == ERANGE) src.fail("'" + w + "' is not a number (" + what + ")");
  return v;
}
long integer(const LineSource& src, const std::string& w, const std::string& what) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(w.c_str(), &end, 10);
  if (w.empty() || *end != '\0' || errno == ERANGE) src.fail("'" + w + "' is not an integer (" + what + ")");
  return v;
}

void expect_item(LineSource& src, const std::string& s, const std::string& item) {
  const std::string p = "ITEM: " + item;
  if (s != p && s.rfind(p + " ", 0) != 0) src.fail("expected 'ITEM: " + item + "', got '" + s.substr(0, 60) + "'");
}

void read_box(LineSource& src, const std::string& header, DumpFrame& fr) {
  const auto w = words(header);  // ITEM: BOX BOUNDS [xy xz yz] bx by bz
  if (w.size() != 6)
    src.fail("only orthogonal boxes are read: expected 'ITEM: BOX BOUNDS bx by bz' (e.g. pp ff pp), got '" + header + "'");
  for (int a = 0; a < 3; ++a) {
    fr.periodic[a] = w[3 + a] == "pp";
    const auto b = words(src.need("the box bounds of axis " + std::string(1, "xyz"[a])));
    if (b.size() != 2) src.fail("expected two box bounds (lo hi), got " + std::to_string(b.size()) + " values");
    fr.lo[a] = number(src, b[0], "box lo");
    fr.hi[a] = number(src, b[1], "box hi");
    if (!(fr.hi[a] > fr.lo[a])) src.fail("box hi must exceed box lo");
  }
}

void read_atoms(LineSource& src, const std::string& header, long n, DumpFrame& fr) {
  const auto w = words(header);
  std::map<std::string, std::size_t> col;
  for (std::size_t k = 2; k < w.size(); ++k) col[w[k]] = k - 2;
  for (const char* need : {"id", "type", "radius", "x", "y", "z", "vx", "vy", "vz"})
    if (!col.count(need))
      src.fail(std::string("the ATOMS columns lack '") + need +
               "': dump with 'dump custom ... id type radius x y z vx vy vz fx fy fz omegax omegay omegaz'");
  auto has = [&](const char* a, const char* b, const char* c) { return col.count(a) && col.count(b) && col.count(c); };
  const bool forces = has("fx", "fy", "fz"), spins = has("omegax", "omegay", "omegaz");
  const std::size_t ncol = w.size() - 2;
  std::vector<long> id(n);
  std::vector<int> type(n);
  std::vector<double> rad(n);
  std::vector<Vec3> x(n), v(n), f(forces ? n : 0), om(spins ? n : 0);
  for (long i = 0; i < n; ++i) {
    const auto a = words(src.need("atom " + std::to_string(i + 1) + " of " + std::to_string(n)));
    if (a.size() != ncol)
      src.fail("expected " + std::to_string(ncol) + " values per atom (" + header.substr(12) + "), got " + std::to_string(a.size()));
    auto val = [&](const char* name) { return number(src, a[col.at(name)], name); };
    id[i] = integer(src, a[col.at("id")], "id");
    type[i] = static_cast<int>(integer(src, a[col.at("type")], "type"));
    rad[i] = val("radius");
    if (!(rad[i] > 0)) src.fail("radius must be positive");
    x[i] = {val("x"), val("y"), val("z")};
    v[i] = {val("vx"), val("vy"), val("vz")};
    if (forces) f[i] = {val("fx"), val("fy"), val("fz")};
    if (spins) om[i] = {val("omegax"), val("omegay"), val("omegaz")};
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return id[a] < id[b]; });
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    if (k > 0 && id[i] == fr.id.back()) src.fail("atom id " + std::to_string(id[i]) + " appears twice in this frame");
    fr.id.push_back(id[i]);
    fr.type.push_back(type[i]);
    fr.radius.push_back(rad[i]);
    fr.x.push_back(x[i]);
    fr.v.push_back(v[i]);
    if (forces) fr.f.push_back(f[i]);
    if (spins) fr.omega.push_back(om[i]);
  }
}

}  // namespace

std::vector<DumpFrame> read_lammps_dump(const std::string& path) {
  LineSource src(path);
  std::vector<DumpFrame> frames;
  for (std::string s; src.next(s);) {
    if (words(s).empty()) continue;
    DumpFrame fr;
    expect_item(src, s, "TIMESTEP");
    fr.timestep = integer(src, words(src.need("the timestep")).at(0), "timestep");
    expect_item(src, src.need("ITEM: NUMBER OF ATOMS"), "NUMBER OF ATOMS");
    const auto nw = words(src.need("the number of atoms"));
    const long n = nw.empty() ? -1 : integer(src, nw[0], "number of atoms");
    if (n < 0) src.fail("the number of atoms must be a non-negative integer");
    const std::string box = src.need("ITEM: BOX BOUNDS");
    expect_item(src, box, "BOX BOUNDS");
    read_box(src, box, fr);
    const std::string atoms = src.need("ITEM: ATOMS");
    expect_item(src, atoms, "ATOMS");
    read_atoms(src, atoms, n, fr);
    if (!frames.empty()) {
      if (fr.timestep <= frames.back().timestep)
        src.fail("timestep " + std::to_string(fr.timestep) + " does not follow " + std::to_string(frames.back().timestep));
      if (fr.id != frames.back().id) src.fail("the frame at timestep " + std::to_string(fr.timestep) + " holds other atoms than the one before");
    }
    frames.push_back(std::move(fr));
  }
  if (frames.empty()) throw InputError(path + ":1: no frames in this LAMMPS dump (empty file?)");
  return frames;
}

std::vector<DumpFrame> read_lammps_dumps(const std::vector<std::string>& paths) {
  std::vector<DumpFrame> all;
  for (const auto& p : paths) {
    auto fr = read_lammps_dump(p);
    if (!all.empty() && fr.front().timestep <= all.back().timestep)
      throw InputError(p + ":2: first timestep " + std::to_string(fr.front().timestep) +
                       " does not follow the previous file's last (" + std::to_string(all.back().timestep) + "); give the dumps in time order");
    if (!all.empty() && fr.front().id != all.back().id)
      throw InputError(p + ":1: holds other atoms than the previous dump file");
    for (auto& f : fr) all.push_back(std::move(f));
  }
  return all;
}

}  // namespace segflow::dem::lammps
