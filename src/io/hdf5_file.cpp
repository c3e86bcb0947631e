#include "io/hdf5_file.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <hdf5.h>
#include <unistd.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace segflow {

namespace {
// Thrown inside a write; Hdf5File turns it into OutputError after closing the file.
struct Hdf5Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void ok(herr_t e, const std::string& what) {
  if (e < 0) throw Hdf5Failure("HDF5: " + what + " failed");
}

struct Handle {  // closes any HDF5 object id
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

std::string parent(const std::string& p) {
  auto k = p.rfind('/');
  return k == 0 || k == std::string::npos ? "/" : p.substr(0, k);
}

void string_attr(hid_t obj, const std::string& name, const std::string& value) {
  Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  ok(H5Tset_size(type.id, value.empty() ? 1 : value.size()), "H5Tset_size");
  ok(H5Tset_cset(type.id, H5T_CSET_UTF8), "H5Tset_cset");
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle a{H5Acreate2(obj, name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  ok(a.id, "H5Acreate " + name);
  ok(H5Awrite(a.id, type.id, value.empty() ? "" : value.c_str()), "H5Awrite " + name);
}

template <class T>
void scalar_attr(hid_t obj, const std::string& name, hid_t type, T value) {
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle a{H5Acreate2(obj, name.c_str(), type, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  ok(a.id, "H5Acreate " + name);
  ok(H5Awrite(a.id, type, &value), "H5Awrite " + name);
}
}  // namespace

long hdf5_create_in_memory(const std::string& name) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions, not stderr dumps
  Handle fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  // Core driver without backing store: the file lives in memory and HDF5 never writes to disk.
  if (H5Pset_fapl_core(fapl.id, 1 << 20, 0) < 0) return -1;
  H5Pset_fclose_degree(fapl.id, H5F_CLOSE_STRONG);  // closing the file closes all it holds
  return H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id);
}

void hdf5_commit_image(long file, const std::string& path) {
  const hid_t f = static_cast<hid_t>(file);
  std::vector<char> image;
  const bool flushed = H5Fflush(f, H5F_SCOPE_GLOBAL) >= 0;
  const ssize_t size = flushed ? H5Fget_file_image(f, nullptr, 0) : -1;
  if (size > 0) {
    image.resize(static_cast<std::size_t>(size));
    if (H5Fget_file_image(f, image.data(), image.size()) != size) image.clear();
  }
  H5Fclose(f);  // in memory: nothing on disk can fail here
  if (image.empty()) throw OutputError("cannot assemble the HDF5 image of '" + path + "' (out of memory?)");
  write_bytes_atomically(path, image.data(), image.size());
}

Hdf5File::Hdf5File(std::string path) : path_(std::move(path)) {
  check_destination(path_, "output file");
  remove_stale_temporaries(std::filesystem::path(path_).parent_path());
  file_ = hdf5_create_in_memory(temporary_path(path_).string());
  if (file_ < 0) throw OutputError("cannot create the in-memory HDF5 file for '" + path_ + "'");
}

Hdf5File::~Hdf5File() {
  if (file_ >= 0) H5Fclose(file_);
}

void Hdf5File::guarded(const std::function<void()>& body) {
  if (file_ < 0) throw std::logic_error("Hdf5File: write after commit or failure: " + path_);
  try {
    body();
  } catch (const Hdf5Failure& e) {
    fail(e.what());
  }
}

void Hdf5File::fail(const std::string& what) {
  if (file_ >= 0) H5Fclose(file_);
  file_ = -1;
  throw OutputError("cannot write '" + path_ + "': " + what);
}

long Hdf5File::ensure_group(const std::string& path) {
  if (path == "/" || path.empty()) return H5Gopen2(file_, "/", H5P_DEFAULT);
  if (H5Lexists(file_, path.c_str(), H5P_DEFAULT) > 0) return H5Oopen(file_, path.c_str(), H5P_DEFAULT);
  Handle lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(lcpl.id, 1);
  hid_t g = H5Gcreate2(file_, path.c_str(), lcpl.id, H5P_DEFAULT, H5P_DEFAULT);
  ok(g, "H5Gcreate " + path);
  return g;
}

void Hdf5File::write(const std::string& path, const std::vector<double>& v, const std::string& units, const std::string& description) {
  write(path, v, v.size(), 1, units, description);
}

void Hdf5File::write(const std::string& path, const std::vector<double>& v, std::size_t rows, std::size_t cols,
                     const std::string& units, const std::string& description) {
  guarded([&] {
    if (rows * cols != v.size()) throw std::logic_error("HDF5 write: shape does not match data for " + path);
    Handle g{static_cast<hid_t>(ensure_group(parent(path))), H5Oclose};
    hsize_t dims[2] = {rows, cols};
    Handle space{H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), H5Sclose};
    Handle d{H5Dcreate2(file_, path.c_str(), H5T_NATIVE_DOUBLE, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose};
    ok(d.id, "H5Dcreate " + path);
    if (!v.empty()) ok(H5Dwrite(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "H5Dwrite " + path);
    string_attr(d.id, "units", units);
    string_attr(d.id, "description", description);
  });
}

void Hdf5File::write_ints(const std::string& path, const std::vector<long>& v, const std::string& description) {
  guarded([&] {
    Handle g{static_cast<hid_t>(ensure_group(parent(path))), H5Oclose};
    hsize_t dims[1] = {v.size()};
    Handle space{H5Screate_simple(1, dims, nullptr), H5Sclose};
    Handle d{H5Dcreate2(file_, path.c_str(), H5T_NATIVE_LONG, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose};
    ok(d.id, "H5Dcreate " + path);
    if (!v.empty()) ok(H5Dwrite(d.id, H5T_NATIVE_LONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "H5Dwrite " + path);
    string_attr(d.id, "description", description);
  });
}

void Hdf5File::attr(const std::string& object, const std::string& name, const std::string& value) {
  guarded([&] {
    Handle o{static_cast<hid_t>(ensure_group(object)), H5Oclose};
    string_attr(o.id, name, value);
  });
}
void Hdf5File::attr(const std::string& object, const std::string& name, double value) {
  guarded([&] {
    Handle o{static_cast<hid_t>(ensure_group(object)), H5Oclose};
    scalar_attr(o.id, name, H5T_NATIVE_DOUBLE, value);
  });
}
void Hdf5File::attr(const std::string& object, const std::string& name, long value) {
  guarded([&] {
    Handle o{static_cast<hid_t>(ensure_group(object)), H5Oclose};
    scalar_attr(o.id, name, H5T_NATIVE_LONG, value);
  });
}

void Hdf5File::commit() {
  if (file_ < 0) throw std::logic_error("Hdf5File::commit on a closed file " + path_);
  const long f = file_;
  file_ = -1;
  hdf5_commit_image(f, path_);
  committed_ = true;
}

std::optional<std::string> hdf5_root_attribute(const std::string& file, const std::string& name) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return std::nullopt;
  Handle f{H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (f.id < 0 || H5Aexists(f.id, name.c_str()) <= 0) return std::nullopt;
  Handle a{H5Aopen(f.id, name.c_str(), H5P_DEFAULT), H5Aclose};
  Handle type{H5Aget_type(a.id), H5Tclose};
  if (a.id < 0 || type.id < 0 || H5Tget_class(type.id) != H5T_STRING || H5Tis_variable_str(type.id) > 0) return std::nullopt;
  std::string value(H5Tget_size(type.id), '\0');
  if (H5Aread(a.id, type.id, value.data()) < 0) return std::nullopt;
  return value.substr(0, value.find('\0'));
}

void hdf5_set_root_attribute(const std::string& file, const std::string& name, const std::string& value) {
  // Edited as an image in memory and written back atomically, so a full disk cannot leave the
  // library holding a half-flushed file (that crashed its shutdown at exit).
  std::ifstream in(file, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw OutputError("cannot read back '" + file + "'");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Handle fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  H5Pset_fapl_core(fapl.id, 1 << 20, 0);
  H5Pset_fclose_degree(fapl.id, H5F_CLOSE_STRONG);
  if (bytes.empty() || H5Pset_file_image(fapl.id, bytes.data(), bytes.size()) < 0)
    throw OutputError("cannot read back '" + file + "' to record its generation");
  // The name only labels the image; HDF5 1.10 refuses one that exists on disk.
  const hid_t f = H5Fopen(temporary_path(file + ".image").c_str(), H5F_ACC_RDWR, fapl.id);
  if (f < 0) throw OutputError("cannot reopen '" + file + "' to record its generation");
  try {
    Handle root{H5Gopen2(f, "/", H5P_DEFAULT), H5Gclose};
    string_attr(root.id, name, value);
  } catch (const Hdf5Failure& e) {
    H5Fclose(f);
    throw OutputError("cannot record the generation in '" + file + "': " + std::string(e.what()));
  }
  hdf5_commit_image(f, file);
}

}  // namespace segflow
