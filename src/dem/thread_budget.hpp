#pragma once
// How many threads the DEM force pass should use right now.
//
// An OpenMP barrier waits for its slowest thread; when the kernel has descheduled one (no idle
// core), two threads run slower than one. The budget therefore counts the cores other processes
// kept busy over the last interval: the machine's busy CPU time (/proc/stat) less this process's
// own CPU time. The 1-min load average, used before, remembers this process's own earlier threads
// and jobs that ended a minute ago, and kept an idle machine on one thread for ~40 s.

#include <optional>

namespace segflow::dem {

// A reading of the machine's and this process's CPU time, in seconds.
struct CpuSample {
  double wall = 0.0;          // steady clock
  double machine_busy = 0.0;  // all cores: user+nice+system+irq+softirq+steal
  double own = 0.0;           // this process, all threads
};

// Cores other processes used between two samples (>= 0).
double others_busy_cores(const CpuSample& before, const CpuSample& after);

// Threads for `idle` idle cores: the nearest whole number, within [1, min(requested, cores)].
int threads_for_idle(double idle, int requested, int cores);

class ThreadBudget {
 public:
  // Threads worth using, at most `requested`. The first call, with no interval yet, counts the
  // runnable tasks of others at this instant (/proc/stat procs_running less the caller).
  int usable(int requested);

 private:
  std::optional<CpuSample> last_;
};

std::optional<CpuSample> read_cpu_sample();  // nullopt where /proc is missing
int cores_available();                       // sched_getaffinity

}  // namespace segflow::dem
