// OpenMP defaults for the programs that compute (fluid_run, fluid_service): idle threads sleep
// instead of spinning, and the default thread count leaves alone the cores other programs keep
// busy (docs/running.md "Threads").
#pragma once

#include <string>
#include <vector>

namespace thinfsi::common {

// When neither OMP_WAIT_POLICY nor GOMP_SPINCOUNT is set, sets OMP_WAIT_POLICY=PASSIVE and
// executes the program again with the same arguments: libgomp reads its settings once, when it is
// loaded, before main(), so setting the variable later would change nothing. Returns without
// doing anything when either variable is set. Call first in main(), before any thread exists.
// If the new execution cannot start, warns on stderr and returns (threads then spin).
void wait_passively_unless_set(char** argv);

// CPU time of one CPU from a /proc/stat "cpuN ..." line, in clock ticks.
struct CpuTicks {
  int cpu = -1;
  unsigned long long busy = 0;  // user + nice + system + irq + softirq + steal
  unsigned long long idle = 0;  // idle + iowait
};

// The per-CPU lines ("cpu0 ...", "cpu1 ...") of a /proc/stat text; the total line is skipped.
std::vector<CpuTicks> parse_proc_stat(const std::string& text);

// How many of `cpus` were busy between two /proc/stat readings: the sum over those CPUs of
// busy ticks / all ticks between `before` and `after` (a CPU missing from either, or with no
// ticks in between, counts as idle).
double busy_cpus(const std::vector<CpuTicks>& before, const std::vector<CpuTicks>& after,
                 const std::vector<int>& cpus);

// The rule for a shared machine: the usable CPUs less the busy ones, rounded to the nearest
// whole CPU, and at least one: max(1, cpus - floor(busy + 1/2)).
int threads_for_shared_machine(int cpus, double busy);

// The default thread count of a computing program and why.
struct ThreadChoice {
  int threads = 1;
  std::string reason;  // e.g. "2 CPUs, 1.0 of them busy with other programs"
};

// OMP_NUM_THREADS when it is set (a positive whole number; otherwise ignored), else
// threads_for_shared_machine() on the CPUs this process may run on (the OpenMP places when
// OMP_PLACES is set, else its affinity mask) and
// their busy share over a `sample_seconds` look at /proc/stat (all the CPUs when /proc/stat
// cannot be read).
ThreadChoice default_threads(double sample_seconds = 0.1);

}  // namespace thinfsi::common
