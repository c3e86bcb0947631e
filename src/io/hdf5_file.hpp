// HDF5 output through the C API. The file is built in memory (HDF5's core driver) and commit()
// writes its image with checked writes under a temporary name (atomic_file.hpp), renamed into
// place: a failed run never leaves a partial file, and a full disk is an ordinary OutputError.
// (Writing through HDF5's own file driver, a failed flush left the file open inside the
// library, whose shutdown at exit then crashed with SIGSEGV.)
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace segflow {

class Hdf5File {
 public:
  explicit Hdf5File(std::string path);  // checks the destination; the file starts in memory
  ~Hdf5File();                          // not committed: discarded, nothing reaches the disk
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  // 1-D or 2-D (rows x cols, row-major) double datasets with `units` and `description` attributes.
  void write(const std::string& path, const std::vector<double>& v, const std::string& units, const std::string& description);
  void write(const std::string& path, const std::vector<double>& v, std::size_t rows, std::size_t cols,
             const std::string& units, const std::string& description);
  void write_ints(const std::string& path, const std::vector<long>& v, const std::string& description);
  void attr(const std::string& object, const std::string& name, const std::string& value);
  void attr(const std::string& object, const std::string& name, double value);
  void attr(const std::string& object, const std::string& name, long value);
  void commit();  // writes the image atomically; OutputError (disk full) leaves nothing
  const std::string& path() const { return path_; }

 private:
  long ensure_group(const std::string& path);  // hid_t
  void guarded(const std::function<void()>& body);  // runs an HDF5 write; a failure goes to fail()
  [[noreturn]] void fail(const std::string& what);  // closes, removes the temporary, throws OutputError
  std::string path_;
  long file_ = -1;  // hid_t
  bool committed_ = false;
};

// For other HDF5 writers (the DEM checkpoint): a file created in memory (hid_t), and its image
// written atomically to `path`, closing the file whatever happens (OutputError on failure).
long hdf5_create_in_memory(const std::string& name);
void hdf5_commit_image(long file, const std::string& path);

// A string attribute of the root group of an existing file; nullopt if the file or attribute
// cannot be read.
std::optional<std::string> hdf5_root_attribute(const std::string& file, const std::string& name);
// Sets a string attribute of the root group of an existing file (OutputError on failure).
void hdf5_set_root_attribute(const std::string& file, const std::string& name, const std::string& value);

}  // namespace segflow
