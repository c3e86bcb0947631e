#include "dem/checkpoint.hpp"

#include <hdf5.h>

#include <cstdio>
#include <stdexcept>
#include <vector>

#include "core/error.hpp"
#include "io/hdf5_file.hpp"

namespace segflow::dem {
namespace {

constexpr int kFormat = 1;

struct H5File {
  hid_t id;
  ~H5File() { if (id >= 0) H5Fclose(id); }
};

void check(herr_t e, const std::string& what) {
  if (e < 0) throw NumericalError("HDF5 checkpoint: failed to " + what);
}

void write_doubles(hid_t f, const char* name, const double* data, std::size_t rows, std::size_t cols) {
  if (rows == 0) return;  // absent dataset = empty
  hsize_t dims[2] = {rows, cols};
  hid_t sp = H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr);
  hid_t ds = H5Dcreate2(f, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t e = ds < 0 ? -1 : H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  if (ds >= 0) H5Dclose(ds);
  H5Sclose(sp);
  check(e, std::string("write ") + name);
}

void write_u32(hid_t f, const char* name, const std::uint32_t* data, std::size_t n) {
  if (n == 0) return;
  hsize_t dims[1] = {n};
  hid_t sp = H5Screate_simple(1, dims, nullptr);
  hid_t ds = H5Dcreate2(f, name, H5T_NATIVE_UINT32, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t e = ds < 0 ? -1 : H5Dwrite(ds, H5T_NATIVE_UINT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  if (ds >= 0) H5Dclose(ds);
  H5Sclose(sp);
  check(e, std::string("write ") + name);
}

// Reads a dataset of `cols` columns; returns the row count (0 if absent).
template <class T>
std::size_t read_any(hid_t f, const char* name, hid_t type, std::vector<T>& out, std::size_t cols) {
  out.clear();
  if (H5Lexists(f, name, H5P_DEFAULT) <= 0) return 0;
  hid_t ds = H5Dopen2(f, name, H5P_DEFAULT);
  if (ds < 0) throw InputError("checkpoint: cannot open dataset " + std::string(name));
  hid_t sp = H5Dget_space(ds);
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(sp, dims, nullptr);
  H5Sclose(sp);
  const std::size_t rows = dims[0];
  out.resize(rows * cols);
  const herr_t e = H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Dclose(ds);
  if (e < 0) throw InputError("checkpoint: cannot read dataset " + std::string(name));
  return rows;
}

void write_attr(hid_t f, const char* name, double v) {
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(f, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t e = H5Awrite(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  H5Sclose(sp);
  check(e, std::string("write attribute ") + name);
}

double read_attr(hid_t f, const char* name) {
  if (H5Aexists(f, name) <= 0) throw InputError("checkpoint: missing attribute " + std::string(name));
  hid_t a = H5Aopen(f, name, H5P_DEFAULT);
  double v = 0;
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  return v;
}

// History is stored as 7 doubles (ft, alpha_max, f_max, alpha_res, r_p) plus flags.
void pack(const std::vector<ContactHistory>& h, std::vector<double>& d, std::vector<std::uint32_t>& fl) {
  d.resize(h.size() * 7);
  fl.resize(h.size());
  for (std::size_t k = 0; k < h.size(); ++k) {
    const ContactHistory& c = h[k];
    double* p = &d[7 * k];
    p[0] = c.ft.x; p[1] = c.ft.y; p[2] = c.ft.z;
    p[3] = c.nh.alpha_max; p[4] = c.nh.f_max; p[5] = c.nh.alpha_res; p[6] = c.nh.r_p;
    fl[k] = c.flags;
  }
}

std::vector<ContactHistory> unpack(const std::vector<double>& d, const std::vector<std::uint32_t>& fl) {
  std::vector<ContactHistory> h(fl.size());
  for (std::size_t k = 0; k < h.size(); ++k) {
    const double* p = &d[7 * k];
    h[k].ft = {p[0], p[1], p[2]};
    h[k].nh = {p[3], p[4], p[5], p[6]};
    h[k].flags = fl[k];
  }
  return h;
}

std::vector<Vec3> to_vec3(const std::vector<double>& d) {
  std::vector<Vec3> v(d.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
  return v;
}

}  // namespace

void write_scene(hid_t f, const SceneState& scene) {
  if (scene.empty()) return;
  const hid_t g = H5Gcreate2(f, "scene", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  check(g < 0 ? -1 : 0, "create group scene");
  for (const auto& [name, v] : scene) write_doubles(g, name.c_str(), v.data(), v.size(), 1);  // empty: absent
  H5Gclose(g);
}

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->push_back(name);
  return 0;
}

SceneState read_scene(hid_t f) {
  SceneState scene;
  if (H5Lexists(f, "scene", H5P_DEFAULT) <= 0) return scene;
  const hid_t g = H5Gopen2(f, "scene", H5P_DEFAULT);
  std::vector<std::string> names;
  H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name, &names);
  for (const auto& n : names) read_any(g, n.c_str(), H5T_NATIVE_DOUBLE, scene[n], 1);
  H5Gclose(g);
  return scene;
}

void write_checkpoint(const Engine& engine, const std::string& path, const SceneState& scene) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  const Engine::State s = engine.save_state();
  {
    // Built in memory and written atomically (io/hdf5_file.hpp): a full disk leaves no file.
    H5File f{static_cast<hid_t>(hdf5_create_in_memory(path + ".checkpoint"))};
    if (f.id < 0) throw OutputError("cannot create checkpoint '" + path + "' in memory");
    write_attr(f.id, "format", kFormat);
    write_attr(f.id, "time", s.time);
    write_attr(f.id, "dt", s.dt);
    write_attr(f.id, "step", static_cast<double>(s.step));
    write_attr(f.id, "particles", static_cast<double>(s.x.size()));
    write_doubles(f.id, "x", &s.x[0].x, s.x.size(), 3);
    write_doubles(f.id, "v", &s.v[0].x, s.v.size(), 3);
    write_doubles(f.id, "w", &s.w[0].x, s.w.size(), 3);
    write_doubles(f.id, "f", &s.f[0].x, s.f.size(), 3);
    write_doubles(f.id, "t", &s.t[0].x, s.t.size(), 3);
    if (!s.group_velocity.empty()) {
      write_doubles(f.id, "group_velocity", &s.group_velocity[0].x, s.group_velocity.size(), 3);
      write_doubles(f.id, "group_force", &s.group_force[0].x, s.group_force.size(), 3);
    }
    write_u32(f.id, "pair_i", s.pair_i.data(), s.pair_i.size());
    write_u32(f.id, "pair_j", s.pair_j.data(), s.pair_j.size());
    std::vector<double> d;
    std::vector<std::uint32_t> fl;
    pack(s.pair_hist, d, fl);
    write_doubles(f.id, "pair_history", d.data(), s.pair_hist.size(), 7);
    write_u32(f.id, "pair_flags", fl.data(), fl.size());
    pack(s.wall_hist, d, fl);
    write_doubles(f.id, "wall_history", d.data(), s.wall_hist.size(), 7);
    write_u32(f.id, "wall_flags", fl.data(), fl.size());
    if (!s.wall_force.empty()) write_doubles(f.id, "wall_force", &s.wall_force[0].x, s.wall_force.size(), 3);
    write_scene(f.id, scene);
    const hid_t id = f.id;
    f.id = -1;
    hdf5_commit_image(id, path);
  }
}

SceneState read_checkpoint(Engine& engine, const std::string& path) {
  H5File f{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)};
  if (f.id < 0) throw InputError("cannot open checkpoint file '" + path + "'");
  if (read_attr(f.id, "format") != kFormat)
    throw InputError("checkpoint '" + path + "' has an unsupported format version");
  Engine::State s;
  s.time = read_attr(f.id, "time");
  s.dt = read_attr(f.id, "dt");
  s.step = static_cast<long>(read_attr(f.id, "step"));
  std::vector<double> d;
  std::vector<std::uint32_t> fl;
  read_any(f.id, "x", H5T_NATIVE_DOUBLE, d, 3); s.x = to_vec3(d);
  read_any(f.id, "v", H5T_NATIVE_DOUBLE, d, 3); s.v = to_vec3(d);
  read_any(f.id, "w", H5T_NATIVE_DOUBLE, d, 3); s.w = to_vec3(d);
  read_any(f.id, "f", H5T_NATIVE_DOUBLE, d, 3); s.f = to_vec3(d);
  read_any(f.id, "t", H5T_NATIVE_DOUBLE, d, 3); s.t = to_vec3(d);
  read_any(f.id, "group_velocity", H5T_NATIVE_DOUBLE, d, 3); s.group_velocity = to_vec3(d);
  read_any(f.id, "group_force", H5T_NATIVE_DOUBLE, d, 3); s.group_force = to_vec3(d);
  read_any(f.id, "pair_i", H5T_NATIVE_UINT32, s.pair_i, 1);
  read_any(f.id, "pair_j", H5T_NATIVE_UINT32, s.pair_j, 1);
  read_any(f.id, "pair_history", H5T_NATIVE_DOUBLE, d, 7);
  read_any(f.id, "pair_flags", H5T_NATIVE_UINT32, fl, 1);
  s.pair_hist = unpack(d, fl);
  read_any(f.id, "wall_history", H5T_NATIVE_DOUBLE, d, 7);
  read_any(f.id, "wall_flags", H5T_NATIVE_UINT32, fl, 1);
  s.wall_hist = unpack(d, fl);
  read_any(f.id, "wall_force", H5T_NATIVE_DOUBLE, d, 3); s.wall_force = to_vec3(d);
  if (s.pair_i.size() != s.pair_j.size() || s.pair_i.size() != s.pair_hist.size())
    throw InputError("checkpoint '" + path + "' is inconsistent (pair arrays differ in length)");
  engine.restore_state(s);
  return read_scene(f.id);
}

}  // namespace segflow::dem
