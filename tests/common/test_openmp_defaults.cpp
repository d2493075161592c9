// The default thread count's rule and its reading of /proc/stat (docs/running.md "Threads").
#include "common/openmp_defaults.hpp"

#include <gtest/gtest.h>
#include <sched.h>

#include <cstdlib>

namespace tc = thinfsi::common;

TEST(ProcStat, ReadsThePerCpuLinesAndSkipsTheTotal) {
  const std::string text =
      "cpu  30 1 10 200 4 1 2 3 0 0\n"
      "cpu0 10 1 5 100 2 1 1 2 0 0\n"
      "cpu1 20 0 5 100 2 0 1 1 0 0\n"
      "intr 12345 0 0\n"
      "ctxt 999\n";
  const std::vector<tc::CpuTicks> t = tc::parse_proc_stat(text);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].cpu, 0);
  EXPECT_EQ(t[0].busy, 10u + 1 + 5 + 1 + 1 + 2);  // user nice system irq softirq steal
  EXPECT_EQ(t[0].idle, 100u + 2);                 // idle iowait
  EXPECT_EQ(t[1].cpu, 1);
  EXPECT_EQ(t[1].busy, 20u + 0 + 5 + 0 + 1 + 1);
  EXPECT_EQ(t[1].idle, 102u);
}

TEST(ProcStat, AcceptsOldKernelsWithFourFieldsAndIgnoresGarbage) {
  const std::vector<tc::CpuTicks> t = tc::parse_proc_stat("cpu3 1 2 3 4\ncpuX 1 2 3 4\ncpu4 1\n");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].cpu, 3);
  EXPECT_EQ(t[0].busy, 6u);
  EXPECT_EQ(t[0].idle, 4u);
}

TEST(BusyCpus, SumsEachCpusBusyShareOverTheCpusAsked) {
  // cpu0: 10 busy of 10 ticks; cpu1: 3 of 10; cpu2: 5 of 10 but not ours.
  const std::vector<tc::CpuTicks> before = {{0, 100, 50}, {1, 100, 50}, {2, 0, 0}};
  const std::vector<tc::CpuTicks> after = {{0, 110, 50}, {1, 103, 57}, {2, 5, 5}};
  EXPECT_DOUBLE_EQ(tc::busy_cpus(before, after, {0, 1}), 1.3);
  EXPECT_DOUBLE_EQ(tc::busy_cpus(before, after, {1}), 0.3);
  EXPECT_DOUBLE_EQ(tc::busy_cpus(before, after, {0, 1, 2}), 1.8);
}

TEST(BusyCpus, CountsMissingCpusAndCpusWithoutTicksAsIdle) {
  const std::vector<tc::CpuTicks> before = {{0, 100, 50}, {1, 7, 7}};
  const std::vector<tc::CpuTicks> after = {{0, 100, 50}, {1, 9, 7}};
  EXPECT_DOUBLE_EQ(tc::busy_cpus(before, after, {0}), 0.0);        // no ticks in between
  EXPECT_DOUBLE_EQ(tc::busy_cpus(before, after, {5}), 0.0);        // not in either reading
  EXPECT_DOUBLE_EQ(tc::busy_cpus(before, after, {0, 1, 5}), 1.0);  // only cpu1's 2 of 2 ticks
}

TEST(SharedMachineRule, LeavesTheBusyCpusAndKeepsAtLeastOne) {
  EXPECT_EQ(tc::threads_for_shared_machine(2, 0.0), 2);
  EXPECT_EQ(tc::threads_for_shared_machine(2, 0.49), 2);
  EXPECT_EQ(tc::threads_for_shared_machine(2, 0.5), 1);
  EXPECT_EQ(tc::threads_for_shared_machine(2, 1.0), 1);
  EXPECT_EQ(tc::threads_for_shared_machine(2, 2.0), 1);
  EXPECT_EQ(tc::threads_for_shared_machine(16, 3.6), 12);
  EXPECT_EQ(tc::threads_for_shared_machine(1, 0.9), 1);
}

TEST(DefaultThreads, TakesOmpNumThreadsWhenSet) {
  ::setenv("OMP_NUM_THREADS", "3,1", 1);
  const tc::ThreadChoice c = tc::default_threads(0.0);
  ::unsetenv("OMP_NUM_THREADS");
  EXPECT_EQ(c.threads, 3);
  EXPECT_EQ(c.reason, "OMP_NUM_THREADS=3,1");
}

TEST(DefaultThreads, OtherwiseCountsTheCpusOfTheAffinityMask) {
  ::unsetenv("OMP_NUM_THREADS");
  cpu_set_t all;
  ASSERT_EQ(::sched_getaffinity(0, sizeof all, &all), 0);
  int first = 0;
  while (!CPU_ISSET(first, &all))
    ++first;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(first, &one);
  ASSERT_EQ(::sched_setaffinity(0, sizeof one, &one), 0);
  const tc::ThreadChoice c = tc::default_threads(0.05);
  ASSERT_EQ(::sched_setaffinity(0, sizeof all, &all), 0);
  EXPECT_EQ(c.threads, 1);
  EXPECT_EQ(c.reason.rfind("1 CPU, ", 0), 0u) << c.reason;
  EXPECT_NE(c.reason.find(" of them busy with other programs"), std::string::npos) << c.reason;
}
