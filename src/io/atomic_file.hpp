// Temporaries that a later run can recognise, and the one way segflow writes a file atomically.
//
// A temporary for `dir/name` is `dir/.name.segflow-tmp-HOST-PID`: hidden, and naming the process
// that owns it. A killed run cannot clean up after itself, so every writer first removes the
// temporaries in its directory whose process (on this host) no longer exists.
#pragma once
#include <filesystem>
#include <functional>
#include <string>

namespace segflow {

// The temporary name this process uses for `final_path` (same directory, so rename is atomic).
std::filesystem::path temporary_path(const std::filesystem::path& final_path);

// True for a name made by temporary_path() by some process.
bool is_segflow_temporary(const std::string& filename);

// Removes (recursively) the temporaries in `dir` left by processes of this host that have exited.
// Returns how many were removed; unreadable directories are skipped.
int remove_stale_temporaries(const std::filesystem::path& dir);

// Refuses, with InputError (exit 2), a destination that cannot be written: a directory, a missing
// or unwritable parent directory. `what` names it for the message (e.g. "--out").
void check_destination(const std::filesystem::path& final_path, const std::string& what);

// Calls write(temporary) and renames the temporary to `final_path`. If write throws, or the
// rename fails, the temporary is removed and nothing is left under either name; an I/O failure
// (disk full) becomes OutputError.
void write_atomically(const std::filesystem::path& final_path, const std::function<void(const std::string&)>& write);

// Writes `text` (or `size` bytes at `data`) to `final_path` atomically, checking every write
// and the close, so a full disk is an OutputError and leaves no file.
void write_text_atomically(const std::filesystem::path& final_path, const std::string& text);
void write_bytes_atomically(const std::filesystem::path& final_path, const char* data, std::size_t size);

}  // namespace segflow
