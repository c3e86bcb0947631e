// Error types shared by every layer. Input errors carry the user's file position so the
// CLI can print `file:line:column: key: message` and exit with status 2.
#pragma once
#include <stdexcept>
#include <string>

namespace segflow {

struct SourcePos {
  std::string file;  // empty when the value came from the command line or a default
  int line = 0;
  int column = 0;
  std::string str() const;  // "file:line:col" or "<command line>"
};

// Bad usage or input: exit status 2.
class InputError : public std::runtime_error {
 public:
  InputError(const SourcePos& where, std::string key, const std::string& what);
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// Solver failure (CVODE flag, non-finite state...): exit status 3.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An output could not be written during a run (disk full, quota, a destination removed under
// the run): exit status 3, like a numerical failure. Nothing partial is left under a final name.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace segflow
