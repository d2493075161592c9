#include "collectives.hpp"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <thread>
#include <utility>

#include "mpi_team.hpp"

namespace thinfsi::fluid_parallel {
namespace {

// One message each way (a null `out` or `in`: none that way; the values here are never empty).
void exchange(MPI_Comm comm, const void* out, int n_out, int to, void* in, int n_in, int from,
              MPI_Datatype type, int tag) {
  MPI_Request r[2];
  int count = 0;
  if (in) MPI_Irecv(in, n_in, type, from, tag, comm, &r[count++]);
  if (out) MPI_Isend(out, n_out, type, to, tag, comm, &r[count++]);
  wait_all(count, r);
}

}  // namespace

double min_over_ranks(MPI_Comm comm, double value, int tag) {
  int rank = 0, n = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &n);
  int p = 1;  // the largest power of two <= n
  while (2 * p <= n)
    p *= 2;
  const int extra = n - p;  // ranks 2k + 1 < 2 extra fold into 2k, which stand for both
  double other = 0;
  if (rank < 2 * extra && rank % 2 == 1) {
    exchange(comm, &value, 1, rank - 1, nullptr, 0, 0, MPI_DOUBLE, tag);
    exchange(comm, nullptr, 0, 0, &value, 1, rank - 1, MPI_DOUBLE, tag);  // the result
    return value;
  }
  if (rank < 2 * extra) {
    exchange(comm, nullptr, 0, 0, &other, 1, rank + 1, MPI_DOUBLE, tag);
    value = std::min(value, other);
  }
  // the p standing ranks, numbered 0 .. p - 1
  const int me = rank < 2 * extra ? rank / 2 : rank - extra;
  auto real = [extra](int v) { return v < extra ? 2 * v : v + extra; };
  for (int step = 1; step < p; step *= 2) {
    const int peer = real(me ^ step);
    exchange(comm, &value, 1, peer, &other, 1, peer, MPI_DOUBLE, tag);
    value = std::min(value, other);
  }
  if (rank < 2 * extra) exchange(comm, &value, 1, rank + 1, nullptr, 0, 0, MPI_DOUBLE, tag);
  return value;
}

std::vector<double> tree_combine(MPI_Comm comm, std::vector<double> mine, int tag,
                                 const Join& join) {
  int rank = 0, n = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &n);
  // After the round of `step`, a rank r whose bits up to `step` are clear holds the values of
  // ranks r to r + 2 step - 1 joined; one with the bit `step` set has sent its own to r - step.
  std::vector<double> theirs;
  for (int step = 1; step < n; step *= 2) {
    MPI_Request request;  // (not exchange(): a rank with no values still sends its empty message)
    if (rank & step) {
      MPI_Isend(mine.data(), int(mine.size()), MPI_DOUBLE, rank - step, tag, comm, &request);
      wait_all(1, &request);
      return {};
    }
    const int from = rank + step;
    if (from >= n) continue;
    MPI_Status status;
    for (int flag = 0, probes = 0; !flag; ++probes) {  // the size is the message's own
      MPI_Iprobe(from, tag, comm, &flag, &status);
      if (!flag && probes > 200) std::this_thread::sleep_for(std::chrono::microseconds(20));
    }
    int count = 0;
    MPI_Get_count(&status, MPI_DOUBLE, &count);
    theirs.resize(std::size_t(count));
    MPI_Irecv(theirs.data(), count, MPI_DOUBLE, from, tag, comm, &request);
    wait_all(1, &request);
    join(mine, theirs);
  }
  return mine;
}

std::vector<double> tree_gather(MPI_Comm comm, std::vector<double> mine, int tag) {
  return tree_combine(comm, std::move(mine), tag,
                      [](std::vector<double>& to, const std::vector<double>& next) {
                        to.insert(to.end(), next.begin(), next.end());
                      });
}

std::vector<int> all_blocks(MPI_Comm comm, const int* mine, int per, int tag) {
  int rank = 0, n = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &n);
  const std::size_t block = std::size_t(per);
  // buf[k] is rank (rank + k) mod n's block for k < have; each round takes as many as it has
  // (fewer at the end) from rank + have, which sends its first ones, to rank - have.
  std::vector<int> buf(std::size_t(n) * block);
  std::copy_n(mine, block, buf.data());
  for (int have = 1; have < n;) {
    const int count = std::min(have, n - have);
    exchange(comm, buf.data(), count * per, (rank - have + n) % n, buf.data() + have * block,
             count * per, (rank + have) % n, MPI_INT, tag);
    have += count;
  }
  std::vector<int> out(buf.size());
  for (int k = 0; k < n; ++k)
    std::copy_n(buf.data() + std::size_t(k) * block, block,
                out.data() + std::size_t((rank + k) % n) * block);
  return out;
}

}  // namespace thinfsi::fluid_parallel
