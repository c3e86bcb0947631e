// Runs the segflow executable (run_segflow: test targets that define SEGFLOW_BINARY) or any shell
// command from a test: exit status (or the signal that killed it) and output; a fresh directory per test.
#pragma once
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

// Built with AddressSanitizer (which reserves terabytes of address space, so `ulimit -v` tests
// cannot run, and which checks leaks itself).
#if defined(__SANITIZE_ADDRESS__)
#define SEGFLOW_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SEGFLOW_UNDER_ASAN 1
#endif
#endif

namespace segflow::test {

struct CliResult {
  int status = -1;     // exit status; -1 when killed by a signal
  int signal = 0;      // the signal, when killed
  std::string output;  // stdout (+ stderr unless dropped)
  double cpu_s = 0.0;  // CPU time (user + system) of the command and its children: unlike wall
                       // time it does not grow when the machine is loaded
};

// CPU time of this process's waited-for children so far.
inline double children_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Runs a shell command and collects its output and how it ended.
inline CliResult run_command(const std::string& cmd) {
  CliResult r;
  const double cpu0 = children_cpu_s();
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) r.output.append(buf.data(), n);
  const int st = pclose(p);
  r.cpu_s = children_cpu_s() - cpu0;
  if (WIFEXITED(st)) r.status = WEXITSTATUS(st);
  if (WIFSIGNALED(st)) r.signal = WTERMSIG(st);  // `exec` makes segflow the shell itself
  return r;
}

// A shell command line of several parts (cd, environment, mpirun, lmp) with stderr in the output.
inline CliResult run_shell(const std::string& cmd) { return run_command(cmd + " 2>&1"); }

#ifdef SEGFLOW_BINARY
// The test target's segflow (SEGFLOW_BINARY) in `cwd`; `prefix` runs before the binary in the
// same shell (ulimit, trap); `args` follow it. stderr is part of the output.
inline CliResult run_segflow(const std::string& args, const std::filesystem::path& cwd,
                             const std::string& prefix = "") {
  return run_command("cd '" + cwd.string() + "' && " + prefix + " exec '" SEGFLOW_BINARY "' " + args + " 2>&1");
}

// The same from the test's working directory, with stderr kept in the output or dropped (for
// tests that parse stdout as JSON while segflow may warn).
enum class Stderr { kept, dropped };
inline CliResult run_segflow(const std::string& args, Stderr err = Stderr::kept) {
  return run_command("exec '" SEGFLOW_BINARY "' " + args + (err == Stderr::kept ? " 2>&1" : " 2>/dev/null"));
}
#endif  // SEGFLOW_BINARY

// A fresh directory per test, removed afterwards: its name has the suite, the test and the pid,
// so tests run in parallel (ctest -j, several clones on one machine) never share one, and a
// directory left by a killed run with a reused pid is emptied first.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* t = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("segflow_") + t->test_suite_name() + "." + t->name() + "_" + std::to_string(::getpid());
    std::replace(name.begin(), name.end(), '/', '_');  // parameterised tests: Suite/Name/param
    dir_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::permissions(dir_, std::filesystem::perms::owner_all, std::filesystem::perm_options::add, ec);
    std::filesystem::remove_all(dir_, ec);
  }
  // Writes `text` to dir_/name; returns the path.
  std::string write(const std::string& name, const std::string& text) const {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::vector<std::string> files() const {  // names in dir_, recursively, sorted
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir_))
      out.push_back(std::filesystem::relative(e.path(), dir_).string());
    std::sort(out.begin(), out.end());
    return out;
  }
  std::filesystem::path dir_;
};

}  // namespace segflow::test
