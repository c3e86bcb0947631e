// The DEM thread budget: others' cores from CPU-time samples, and the thread count chosen.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "dem/thread_budget.hpp"

using namespace segflow::dem;

TEST(ThreadBudget, OthersAreMachineBusyTimeLessOwnTime) {
  // 2 s: the machine was busy 3.0 core-seconds, 2.0 of them this process's own threads.
  const CpuSample a{10.0, 100.0, 5.0}, b{12.0, 103.0, 7.0};
  EXPECT_DOUBLE_EQ(others_busy_cores(a, b), 0.5);
  // Own time counted a jiffy more than the machine's (clock granularity): never negative.
  EXPECT_DOUBLE_EQ(others_busy_cores(a, CpuSample{12.0, 101.99, 7.0}), 0.0);
  EXPECT_DOUBLE_EQ(others_busy_cores(a, a), 0.0);  // no interval
}

TEST(ThreadBudget, ThreadsAreTheNearestWholeIdleCoreCount) {
  EXPECT_EQ(threads_for_idle(2.0, 2, 2), 2);
  EXPECT_EQ(threads_for_idle(1.6, 2, 2), 2);
  EXPECT_EQ(threads_for_idle(1.4, 2, 2), 1);  // a busy other process: one thread
  EXPECT_EQ(threads_for_idle(-3.0, 2, 2), 1); // oversubscribed: still one
  EXPECT_EQ(threads_for_idle(7.8, 4, 8), 4);  // never above the request
  EXPECT_EQ(threads_for_idle(7.8, 16, 8), 8); // nor above the cores
}

TEST(ThreadBudget, OwnBusyThreadsAreNotCountedAsOthers) {
  // This process burns 0.2 s of CPU on one thread between two samples (however long a loaded
  // machine makes that take): the machine's busy time includes it, to the 10 ms tick of
  // /proc/stat on each of the cores.
  const auto before = read_cpu_sample();
  if (!before) GTEST_SKIP() << "no /proc/stat";
  const auto t0 = std::chrono::steady_clock::now();
  volatile double x = 0;
  auto after = read_cpu_sample();
  while (after->own - before->own < 0.2 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30)) {
    for (int k = 0; k < 100000; ++k) x = x + 1.0;
    after = read_cpu_sample();
  }
  ASSERT_TRUE(after);
  ASSERT_GE(after->own - before->own, 0.2);
  EXPECT_GE(after->machine_busy - before->machine_busy,
            after->own - before->own - 0.01 * 2 * cores_available());
  ThreadBudget budget;
  EXPECT_EQ(budget.usable(1), 1);
  const int t = budget.usable(64);
  EXPECT_GE(t, 1);
  EXPECT_LE(t, cores_available());
}
