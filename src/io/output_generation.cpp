#include "io/output_generation.hpp"

#include <algorithm>
#include <sstream>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_file.hpp"

namespace fs = std::filesystem;

namespace segflow {

namespace {

constexpr const char* kManifest = "generation_files";

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream is(s);
  for (std::string line; std::getline(is, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

// A manifest entry may only name a plain file beside the main file.
bool plain_name(const std::string& n) {
  return !n.empty() && n != "." && n != ".." && n.find('/') == std::string::npos;
}

void move_into_place(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) throw OutputError("cannot move output into place as '" + to.string() + "': " + ec.message());
}

}  // namespace

OutputGeneration::OutputGeneration(fs::path main_file, const std::string& what) : main_(std::move(main_file)) {
  check_destination(main_, what);
  main_ = fs::absolute(main_);
  remove_stale_temporaries(main_.parent_path());
  staging_ = temporary_path(main_);
  std::error_code ec;
  fs::create_directory(staging_, ec);
  if (ec) throw InputError(what + ": cannot create files in '" + main_.parent_path().string() + "': " + ec.message());
}

OutputGeneration::~OutputGeneration() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

std::string OutputGeneration::staged(const std::string& name) const { return (staging_ / name).string(); }

std::vector<fs::path> OutputGeneration::commit() {
  const std::string main_name = main_.filename().string();
  std::vector<std::string> sidecars;
  bool have_main = false;
  for (const auto& e : fs::directory_iterator(staging_)) {
    const std::string n = e.path().filename().string();
    if (is_segflow_temporary(n)) continue;  // a writer's own unfinished temporary
    if (n == main_name) have_main = true;
    else sidecars.push_back(n);
  }
  if (!have_main) throw std::logic_error("output generation committed without its main file " + main_name);
  std::sort(sidecars.begin(), sidecars.end());
  std::string manifest;
  for (const auto& n : sidecars) manifest += n + "\n";
  hdf5_set_root_attribute(staged_main(), kManifest, manifest);

  const fs::path dir = main_.parent_path();
  std::vector<std::string> old;
  if (auto m = hdf5_root_attribute(main_.string(), kManifest)) old = split_lines(*m);
  std::error_code ec;
  fs::remove(main_, ec);  // first: from here on no main file pairs with mixed sidecars
  for (const auto& n : old)
    if (plain_name(n) && n != main_name && std::find(sidecars.begin(), sidecars.end(), n) == sidecars.end())
      fs::remove(dir / n, ec);
  std::vector<fs::path> out;
  for (const auto& n : sidecars) {
    move_into_place(staging_ / n, dir / n);
    out.push_back(dir / n);
  }
  move_into_place(staging_ / main_name, main_);
  out.push_back(main_);
  committed_ = true;
  fs::remove_all(staging_, ec);
  return out;
}

}  // namespace segflow
