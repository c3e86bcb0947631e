// A run's outputs as one generation: a main HDF5 file and its sidecars (XDMF, PNG, ...) are
// written into a hidden staging directory beside the destination and moved into place together
// at commit(). The main file lists its sidecars (root attribute `generation_files`), so the
// next commit over it removes exactly the old generation's sidecars, including those the new
// run does not write. Order of the commit: old main file, old sidecars, new sidecars, new main
// file last; a main file present therefore always sits beside its own sidecars only.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace segflow {

class OutputGeneration {
 public:
  // Checks the destination (check_destination), removes stale temporaries beside it and creates
  // the staging directory: an unwritable destination fails here, before any work (exit 2).
  explicit OutputGeneration(std::filesystem::path main_file, const std::string& what = "--out");
  ~OutputGeneration();  // not committed: the staging directory and all it holds are removed
  OutputGeneration(const OutputGeneration&) = delete;
  OutputGeneration& operator=(const OutputGeneration&) = delete;

  // Where a writer puts the file that will become `<destination dir>/<name>`.
  std::string staged(const std::string& name) const;
  std::string staged_main() const { return staged(main_.filename().string()); }
  // `<staging>/<stem>`, for writers that derive sidecar names by appending to the stem.
  std::string staged_stem() const { return staged(main_.stem().string()); }
  const std::filesystem::path& main_file() const { return main_; }

  // Moves the generation into place; returns the final paths (main file last). OutputError on
  // a failed move.
  std::vector<std::filesystem::path> commit();

 private:
  std::filesystem::path main_, staging_;
  bool committed_ = false;
};

}  // namespace segflow
