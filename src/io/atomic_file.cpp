#include "io/atomic_file.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <unistd.h>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace segflow {

namespace {

constexpr const char* kMark = ".segflow-tmp-";

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "host";
  std::string h(buf);
  for (char& ch : h)
    if (ch == '/' || ch == '-') ch = '_';  // '-' separates host and pid in the name
  return h;
}

bool process_exists(long pid) { return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM; }

}  // namespace

fs::path temporary_path(const fs::path& final_path) {
  std::string name(1, '.');  // (built by appending: GCC 12 warns falsely on "." + string)
  name += final_path.filename().string();
  name += kMark + host_name() + "-" + std::to_string(::getpid());
  return final_path.parent_path() / name;
}

bool is_segflow_temporary(const std::string& filename) {
  return !filename.empty() && filename[0] == '.' && filename.find(kMark) != std::string::npos;
}

int remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  fs::directory_iterator it(dir.empty() ? fs::path(".") : dir, ec), end;
  if (ec) return 0;
  const std::string host = host_name();
  int removed = 0;
  for (; it != end; it.increment(ec)) {
    if (ec) break;
    const std::string name = it->path().filename().string();
    if (!is_segflow_temporary(name)) continue;
    const std::string owner = name.substr(name.rfind(kMark) + std::char_traits<char>::length(kMark));
    const auto dash = owner.rfind('-');
    if (dash == std::string::npos || owner.substr(0, dash) != host) continue;  // another host's: leave it
    char* tail = nullptr;
    const long pid = std::strtol(owner.c_str() + dash + 1, &tail, 10);
    if (pid <= 0 || *tail != '\0' || pid == ::getpid() || process_exists(pid)) continue;
    std::error_code rm;
    if (fs::remove_all(it->path(), rm) > 0 && !rm) ++removed;
  }
  return removed;
}

void check_destination(const fs::path& final_path, const std::string& what) {
  if (final_path.empty() || !final_path.has_filename())
    throw InputError(what + " '" + final_path.string() + "' names no file");
  const fs::path abs = fs::absolute(final_path);
  std::error_code ec;
  if (fs::is_directory(abs, ec))
    throw InputError(what + " '" + final_path.string() + "' is an existing directory; give a file name inside it");
  const fs::path dir = abs.parent_path();
  if (!fs::is_directory(dir, ec))
    throw InputError(what + ": the directory '" + dir.string() + "' does not exist");
  // access() says yes to root everywhere, and nothing to read-only mounts: create a probe file.
  const fs::path probe = temporary_path(abs);
  std::FILE* f = std::fopen(probe.c_str(), "wx");
  if (!f && errno == EEXIST) return;  // our own temporary already there: the directory is writable
  if (!f) throw InputError(what + ": cannot create files in '" + dir.string() + "': " + std::strerror(errno));
  std::fclose(f);
  fs::remove(probe, ec);
}

void write_atomically(const fs::path& final_path, const std::function<void(const std::string&)>& write) {
  remove_stale_temporaries(final_path.parent_path());
  const fs::path tmp = temporary_path(final_path);
  auto discard = [&] {
    std::error_code ec;
    fs::remove_all(tmp, ec);
  };
  try {
    write(tmp.string());
  } catch (...) {
    discard();
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, final_path, ec);
  if (ec) {
    discard();
    throw OutputError("cannot move the finished output into place as '" + final_path.string() + "': " + ec.message());
  }
}

void write_bytes_atomically(const fs::path& final_path, const char* data, std::size_t size) {
  write_atomically(final_path, [&](const std::string& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw OutputError("cannot create '" + final_path.string() + "': " + std::strerror(errno));
    const bool written = std::fwrite(data, 1, size, f) == size && std::fflush(f) == 0;
    const int err = errno;
    if (std::fclose(f) != 0 || !written)
      throw OutputError("cannot write '" + final_path.string() + "': " + std::strerror(written ? errno : err) +
                        " (disk full or quota exceeded?)");
  });
}

void write_text_atomically(const fs::path& final_path, const std::string& text) {
  write_bytes_atomically(final_path, text.data(), text.size());
}

}  // namespace segflow
