#include "dem/thread_budget.hpp"

#include <sched.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

namespace segflow::dem {
namespace {

double seconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// procs_running of /proc/stat: tasks runnable at this instant, this thread included.
std::optional<int> runnable_tasks() {
  std::ifstream f("/proc/stat");
  std::string key;
  while (f >> key) {
    if (key == "procs_running") {
      int n = 0;
      if (f >> n) return n;
      return std::nullopt;
    }
    f.ignore(1 << 16, '\n');
  }
  return std::nullopt;
}

}  // namespace

std::optional<CpuSample> read_cpu_sample() {
  std::ifstream f("/proc/stat");
  std::string cpu;
  double user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
  if (!(f >> cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal) || cpu != "cpu")
    return std::nullopt;
  const double tick = static_cast<double>(sysconf(_SC_CLK_TCK));
  CpuSample s;
  s.wall = seconds(CLOCK_MONOTONIC);
  s.machine_busy = (user + nice + system + irq + softirq + steal) / tick;
  s.own = seconds(CLOCK_PROCESS_CPUTIME_ID);
  return s;
}

int cores_available() {
  cpu_set_t set;
  CPU_ZERO(&set);
  return sched_getaffinity(0, sizeof(set), &set) == 0 ? CPU_COUNT(&set) : 1;
}

double others_busy_cores(const CpuSample& before, const CpuSample& after) {
  const double dt = after.wall - before.wall;
  if (!(dt > 0.0)) return 0.0;
  const double others = (after.machine_busy - before.machine_busy) - (after.own - before.own);
  return std::max(0.0, others / dt);
}

int threads_for_idle(double idle, int requested, int cores) {
  const int most = std::max(1, std::min(requested, cores));
  return std::clamp(static_cast<int>(std::floor(idle + 0.5)), 1, most);
}

int ThreadBudget::usable(int requested) {
  if (requested <= 1) return 1;
  const int cores = cores_available();
  const std::optional<CpuSample> now = read_cpu_sample();
  if (!now) return std::min(requested, cores);  // no /proc: trust the request
  double others = 0.0;
  if (last_) {
    others = others_busy_cores(*last_, *now);
  } else {
    const std::optional<int> runnable = runnable_tasks();
    others = runnable ? std::max(0, *runnable - 1) : 0.0;
  }
  last_ = now;
  return threads_for_idle(cores - others, requested, cores);
}

}  // namespace segflow::dem
