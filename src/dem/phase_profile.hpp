// Per-phase work of the DEM step, for the two-thread speed-up (issue 15): how much of a step is
// serial, how evenly the threads' loops are loaded, and how many parallel regions and barriers a
// step pays for. Off unless the environment variable SEGFLOW_DEM_PROFILE is set (non-empty, not
// "0") when the engine is constructed; off, every probe is one predictable branch.
//
// Times are CPU seconds of the calling thread (CLOCK_THREAD_CPUTIME_ID), so a thread that the
// kernel deschedules on a loaded machine is not charged for the wait; a thread's work in a loop is
// timed up to the end of its own iterations, before the barrier. Counts (pairs, touching pairs,
// summed slots, particles per thread) do not depend on the load at all.
#pragma once
#include <time.h>

#include <array>
#include <cstdlib>
#include <cstring>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace segflow::dem {

struct PhaseProfile {
  static constexpr int kMaxThreads = 8;
  // Parallel loops, timed per thread.
  enum Loop { kDrift, kPairs, kSum, kFinish, kScan, kRowSort, kMerge, kLoops };
  // Serial code on the master thread.
  enum Serial { kStepSerial, kBuildSerial, kForceSerial, kSerials };
  static constexpr const char* kLoopNames[kLoops] = {"drift", "pairs", "sum_slots", "finish_owned",
                                                       "build_scan", "build_row_sort", "history_merge"};
  static constexpr const char* kSerialNames[kSerials] = {"step_serial", "rebuild_serial",
                                                           "force_serial"};

  bool on = false;
  long steps = 0, rebuilds = 0, regions = 0, barriers = 0;
  std::array<double, kSerials> serial{};
  std::array<std::array<double, kMaxThreads>, kLoops> work{};
  // Per thread, over all force passes: listed pairs, touching pairs, slots summed after the
  // barrier, particles finished (summed, walls, kick).
  std::array<long, kMaxThreads> pairs{}, touching{}, slots{}, particles{};

  static bool enabled_by_env() {
    const char* s = std::getenv("SEGFLOW_DEM_PROFILE");
    return s && *s && std::strcmp(s, "0") != 0;
  }
  static double thread_cpu() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  static int thread_id() {
#ifdef _OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
  }
  void reset() {
    const bool keep = on;
    *this = PhaseProfile{};
    on = keep;
  }
  // One thread's time in a loop since t0 (thread ids past kMaxThreads are folded in).
  void add_work(Loop l, int tid, double t0) { work[l][tid % kMaxThreads] += thread_cpu() - t0; }
};

}  // namespace segflow::dem
