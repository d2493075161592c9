#include "common/openmp_defaults.hpp"

#include <omp.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

namespace thinfsi::common {
namespace {

// The CPUs of all the OpenMP places, sorted (none when OMP_PLACES is not in use).
std::vector<int> place_cpus() {
  std::vector<int> cpus;
  for (int p = 0; p < omp_get_num_places(); ++p) {
    std::vector<int> ids(std::size_t(std::max(0, omp_get_place_num_procs(p))));
    omp_get_place_proc_ids(p, ids.data());
    cpus.insert(cpus.end(), ids.begin(), ids.end());
  }
  std::sort(cpus.begin(), cpus.end());
  cpus.erase(std::unique(cpus.begin(), cpus.end()), cpus.end());
  return cpus;
}

}  // namespace

void wait_passively_unless_set(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr) return;
  if (::setenv("OMP_WAIT_POLICY", "PASSIVE", 1) != 0) return;
  // With OMP_PROC_BIND set, libgomp has already bound this thread to the first place; the new
  // execution would inherit that one place as its whole affinity mask. Give it back every place.
  if (omp_get_num_places() > 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int cpu : place_cpus())
      if (cpu >= 0 && cpu < CPU_SETSIZE) CPU_SET(cpu, &set);
    if (CPU_COUNT(&set) > 0) ::sched_setaffinity(0, sizeof set, &set);
  }
  ::execv("/proc/self/exe", argv);
  // Only reached when the new execution did not start.
  std::fprintf(stderr,
               "%s: could not restart with OMP_WAIT_POLICY=PASSIVE (execv /proc/self/exe: %s); "
               "idle OpenMP threads will spin. Set OMP_WAIT_POLICY=PASSIVE in the environment "
               "to make them sleep.\n",
               argv[0], std::strerror(errno));
}

std::vector<CpuTicks> parse_proc_stat(const std::string& text) {
  std::vector<CpuTicks> out;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    // "cpuN user nice system idle iowait irq softirq steal guest guest_nice"; guest time is
    // already counted in user and nice.
    if (line.size() < 4 || line.compare(0, 3, "cpu") != 0 || line[3] < '0' || line[3] > '9')
      continue;
    std::istringstream fields(line.substr(3));
    CpuTicks t;
    unsigned long long v[8] = {};
    fields >> t.cpu;
    int n = 0;
    while (n < 8 && fields >> v[n])
      ++n;
    if (n < 4) continue;  // not a line this parser understands
    t.busy = v[0] + v[1] + v[2] + v[5] + v[6] + v[7];
    t.idle = v[3] + v[4];
    out.push_back(t);
  }
  return out;
}

double busy_cpus(const std::vector<CpuTicks>& before, const std::vector<CpuTicks>& after,
                 const std::vector<int>& cpus) {
  auto find = [](const std::vector<CpuTicks>& v, int cpu) -> const CpuTicks* {
    for (const CpuTicks& t : v)
      if (t.cpu == cpu) return &t;
    return nullptr;
  };
  double busy = 0;
  for (int cpu : cpus) {
    const CpuTicks* a = find(before, cpu);
    const CpuTicks* b = find(after, cpu);
    if (a == nullptr || b == nullptr || b->busy < a->busy || b->idle < a->idle) continue;
    const double db = double(b->busy - a->busy), di = double(b->idle - a->idle);
    if (db + di > 0) busy += db / (db + di);
  }
  return busy;
}

int threads_for_shared_machine(int cpus, double busy) {
  const int taken = int(std::floor(busy + 0.5));
  return std::max(1, cpus - taken);
}

namespace {

std::string read_file(const char* path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The CPUs this process may compute on: those of the OpenMP places when OMP_PLACES is set (libgomp
// then binds the initial thread to the first place at load, so the thread's own affinity mask is
// one place), else the affinity mask, else every online CPU.
std::vector<int> usable_cpus() {
  std::vector<int> cpus = place_cpus();
  if (!cpus.empty()) return cpus;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) {
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) cpus.push_back(c);
  }
  if (cpus.empty()) {
    const long n = ::sysconf(_SC_NPROCESSORS_ONLN);
    for (int c = 0; c < std::max(1L, n); ++c)
      cpus.push_back(c);
  }
  return cpus;
}

std::string format_busy(double busy) {
  char s[32];
  std::snprintf(s, sizeof s, "%.1f", busy);
  return s;
}

}  // namespace

ThreadChoice default_threads(double sample_seconds) {
  if (const char* env = std::getenv("OMP_NUM_THREADS")) {
    const int n = std::atoi(env);  // "4" or the first level of "4,2"
    if (n > 0) return {n, std::string("OMP_NUM_THREADS=") + env};
  }
  const std::vector<int> cpus = usable_cpus();
  const int n = int(cpus.size());
  const std::string plural = n == 1 ? " CPU" : " CPUs";
  const std::vector<CpuTicks> before = parse_proc_stat(read_file("/proc/stat"));
  if (before.empty()) return {n, std::to_string(n) + plural + " (no /proc/stat to see their load)"};
  std::this_thread::sleep_for(std::chrono::duration<double>(sample_seconds));
  const std::vector<CpuTicks> after = parse_proc_stat(read_file("/proc/stat"));
  const double busy = busy_cpus(before, after, cpus);
  return {
      threads_for_shared_machine(n, busy),
      std::to_string(n) + plural + ", " + format_busy(busy) + " of them busy with other programs"};
}

}  // namespace thinfsi::common
