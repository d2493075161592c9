#include "mpi_team.hpp"

#include "collectives.hpp"
#include "failure.hpp"
#include "gathered_sums.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <thread>

namespace thinfsi::fluid_parallel {

void wait_all(int n, MPI_Request* requests) {
  int done = 0;
  for (int tests = 0;; ++tests) {
    MPI_Testall(n, requests, &done, MPI_STATUSES_IGNORE);
    if (done) return;
    if (tests > 200) std::this_thread::sleep_for(std::chrono::microseconds(20));
  }
}

std::vector<int> row_starts(int ny, int ranks, int min_rows, const char* axis) {
  const bool y = axis[0] == 'y';
  if (ranks < 1 || ny / ranks < min_rows)
    throw std::invalid_argument("fluid ranks: " + std::to_string(ranks) + " blocks of the grid's " +
                                std::to_string(ny) + (y ? " rows" : " columns") +
                                " leave fewer than " + std::to_string(min_rows) + " " +
                                (y ? "rows" : "columns") + " to a block; use at most " +
                                std::to_string(std::max(1, ny / min_rows)) + " ranks along " +
                                axis + " (--process-grid PxQ, or fewer --ranks)");
  std::vector<int> s(std::size_t(ranks) + 1);
  for (int r = 0; r <= ranks; ++r)
    s[std::size_t(r)] = int(std::int64_t(ny) * r / ranks);
  return s;
}

std::array<int, 2> choose_process_grid(std::array<int, 2> given, int ranks, int nx, int ny) {
  if (given[0] > 0) return given;
  int dims[2] = {0, 0};
  MPI_Dims_create(ranks, 2, dims);  // dims[0] >= dims[1]
  return nx >= ny ? std::array<int, 2>{dims[0], dims[1]} : std::array<int, 2>{dims[1], dims[0]};
}

MpiTeam::MpiTeam(MPI_Comm comm, int nx, int ny, std::array<int, 2> grid, Periodic periodic)
    : comm_(comm), np_(grid[0]), nq_(grid[1]) {
  MPI_Comm_rank(comm, &rank_);
  MPI_Comm_size(comm, &size_);
  if (np_ * nq_ != size_)
    throw std::invalid_argument("fluid ranks: a process grid of " + std::to_string(np_) + "x" +
                                std::to_string(nq_) + " blocks for " + std::to_string(size_) +
                                " ranks; give P x Q = " + std::to_string(size_));
  p_ = rank_ % np_, q_ = rank_ / np_;
  starts_ = row_starts(ny, nq_, thinfsi::fluid::kHalo, "y");
  cols_ = row_starts(nx, np_, thinfsi::fluid::kHalo, "x");
  if (np_ > 1 && ny < 2)
    throw std::invalid_argument(
        "fluid ranks: a grid of one row is not split along x; use "
        "--process-grid 1x" +
        std::to_string(size_));
  blocks_.emplace(cols_, starts_);
  // One block along a direction: the domain's halo there is filled by the boundaries alone.
  if (q_ > 0 || (periodic.y && nq_ > 1)) below_ = rank_of(p_, (q_ + nq_ - 1) % nq_);
  if (q_ + 1 < nq_ || (periodic.y && nq_ > 1)) above_ = rank_of(p_, (q_ + 1) % nq_);
  if (p_ > 0 || (periodic.x && np_ > 1)) left_ = rank_of((p_ + np_ - 1) % np_, q_);
  if (p_ + 1 < np_ || (periodic.x && np_ > 1)) right_ = rank_of((p_ + 1) % np_, q_);
}

namespace {
// The process's peak resident memory so far (VmHWM of /proc/self/status) in KiB; -1 where the
// system does not say.
long peak_resident_kib() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return -1;
  long kib = -1;
  char line[256];
  while (std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "VmHWM: %ld kB", &kib) == 1) break;
  std::fclose(f);
  return kib;
}
}  // namespace

MpiTeam::~MpiTeam() {
  if (stages_ == 0) return;
  std::fprintf(stderr,
               "fluid rank %d of %d (block %d,%d of %dx%d): columns [%d, %d) of rows [%d, %d), "
               "%ld stages; per stage %.1f us exchanging halos, %.1f us the band; the last band "
               "window columns [%d, %d) of rows [%d, %d), %zu band cells; peak resident memory "
               "%.1f MiB\n",
               rank_, size_, p_, q_, np_, nq_, col_begin(), col_end(), row_begin(), row_end(),
               stages_, 1e6 * halo_s_ / double(stages_), 1e6 * band_s_ / double(stages_),
               last_window_.i0, last_window_.i1, last_window_.j0, last_window_.j1, last_cells_,
               double(peak_resident_kib()) / 1024.0);
}

int MpiTeam::owner(int i, int j) const {
  return blocks_->owner(i, j);
}

// Phase 1: columns [i1 - ng, i1) go right and [i0, i0 + ng) left, over rows [j0 - ng, j1 + ng)
// (the halo rows are refreshed by phase 2 where a neighbour owns them).
void MpiTeam::exchange_columns(thinfsi::fluid::Field4& U) {
  if (left_ == MPI_PROC_NULL && right_ == MPI_PROC_NULL) return;
  const thinfsi::fluid::Extent& e = U.ext;
  const int j0 = row_begin() - e.ng, j1 = row_end() + e.ng, i0 = col_begin(), i1 = col_end();
  const std::size_t n = 4 * std::size_t(e.ng) * std::size_t(j1 - j0);
  send_.resize(2 * n), recv_.resize(2 * n);
  auto strip = [&](int i, double* buffer, bool pack) {
    for (int k = 0; k < 4; ++k)
      for (int j = j0; j < j1; ++j) {
        double* cell = U[k] + e.idx(i, j);
        for (int g = 0; g < e.ng; ++g, ++buffer)
          pack ? void(*buffer = cell[g]) : void(cell[g] = *buffer);
      }
  };
  strip(i1 - e.ng, send_.data(), true);  // [rightwards | leftwards]
  strip(i0, send_.data() + n, true);
  MPI_Request r[4];
  MPI_Irecv(recv_.data(), int(n), MPI_DOUBLE, left_, 1, comm_, &r[0]);
  MPI_Irecv(recv_.data() + n, int(n), MPI_DOUBLE, right_, 2, comm_, &r[1]);
  MPI_Isend(send_.data(), int(n), MPI_DOUBLE, right_, 1, comm_, &r[2]);
  MPI_Isend(send_.data() + n, int(n), MPI_DOUBLE, left_, 2, comm_, &r[3]);
  wait_all(4, r);
  if (left_ != MPI_PROC_NULL) strip(i0 - e.ng, recv_.data(), false);
  if (right_ != MPI_PROC_NULL) strip(i1, recv_.data() + n, false);
}

// Phase 2: rows [j1 - ng, j1) go up and [j0, j0 + ng) down, over columns [i0 - ng, i1 + ng).
void MpiTeam::exchange_rows(thinfsi::fluid::Field4& U) {
  const thinfsi::fluid::Extent& e = U.ext;
  const int i0 = col_begin() - e.ng, w = col_end() - col_begin() + 2 * e.ng;
  const int rb = row_begin(), re = row_end();
  const std::size_t n = 4 * std::size_t(e.ng) * std::size_t(w);
  auto strip = [&](int j, double* buffer, bool pack) {
    for (int k = 0; k < 4; ++k)
      for (int g = 0; g < e.ng; ++g, buffer += w) {
        double* cell = U[k] + e.idx(i0, j + g);
        pack ? void(std::copy_n(cell, w, buffer)) : void(std::copy_n(buffer, w, cell));
      }
  };
  send_.resize(2 * n), recv_.resize(2 * n);
  strip(re - e.ng, send_.data(), true);  // [upwards | downwards]
  strip(rb, send_.data() + n, true);
  MPI_Request r[4];
  MPI_Irecv(recv_.data(), int(n), MPI_DOUBLE, below_, 3, comm_, &r[0]);
  MPI_Irecv(recv_.data() + n, int(n), MPI_DOUBLE, above_, 4, comm_, &r[1]);
  MPI_Isend(send_.data(), int(n), MPI_DOUBLE, above_, 3, comm_, &r[2]);
  MPI_Isend(send_.data() + n, int(n), MPI_DOUBLE, below_, 4, comm_, &r[3]);
  wait_all(4, r);
  if (below_ != MPI_PROC_NULL) strip(rb - e.ng, recv_.data(), false);
  if (above_ != MPI_PROC_NULL) strip(re, recv_.data() + n, false);
}

void MpiTeam::conserved(thinfsi::fluid::Field4& U) {
  const double t0 = MPI_Wtime();
  exchange_columns(U);
  exchange_rows(U);
  halo_s_ += MPI_Wtime() - t0;
  ++stages_;
}

void MpiTeam::primitives(thinfsi::fluid::Field4& W) {
  const double t0 = MPI_Wtime();
  for (const thinfsi::fluid_service::SharedBand& b : bands_)  // no overlaps: any order
    share_band(*b.band, W, *b.outside);
  band_s_ += MPI_Wtime() - t0;
}

// Each rank keeps the band in its window only (ghost::GhostFluid::place). A band cell of the
// window that another rank owns comes from that rank; the ranks tell one another their windows
// (one allgather of four numbers), and both sides list the cells in band order (a window's band
// lists its cells in the whole band's order), so the counts need no message. A rank exchanges
// with those whose own cells meet its window and those whose window meets its own cells.
//
// Those lists (the plan) change only when the bands do, which is when set_bands() is called, on
// every rank at the same point (after a rod is set or moved, after a restore): so a band's plan is
// made at its first share after set_bands() and kept for the shares after it (four a step: after
// the move, at each stage, after the step), and the allgather is done once a move, not once a
// share. A band rebuilt without set_bands() would leave its plan stale: refused (logic_error).
const MpiTeam::Plan& MpiTeam::plan_for(const thinfsi::ghost::Band& band, int ng) {
  for (const Plan& p : plans_) {
    if (p.band != &band) continue;
    if (p.generation != band.generation())
      throw std::logic_error(
          "share_band: the band was rebuilt after its exchange plan was made "
          "but set_bands() was not called (every rank must call it after it "
          "sets or moves a rod)");
    return p;
  }
  const thinfsi::ghost::CellBox& mine = band.window();
  const int box[4] = {mine.i0, mine.i1, mine.j0, mine.j1};
  const std::vector<int> all = all_blocks(comm_, box, 4, 12);
  std::vector<thinfsi::ghost::CellBox> windows(static_cast<std::size_t>(size_));
  for (std::size_t r = 0; r < windows.size(); ++r)
    windows[r] = {all[4 * r], all[4 * r + 1], all[4 * r + 2], all[4 * r + 3]};
  plans_.push_back({&band, band.generation(), make_band_plan(band, rank_, *blocks_, ng, windows)});
  return plans_.back();
}

void MpiTeam::share_band(const thinfsi::ghost::Band& band, thinfsi::fluid::Field4& F,
                         std::vector<double>& outside) {
  last_window_ = band.window(), last_cells_ = band.size();
  const BandPlan& plan = plan_for(band, F.ext.ng).exchange;
  pack_sends(plan, band, F, send_);
  recv_.resize(4 * plan.received());
  std::vector<MPI_Request> requests;
  requests.reserve(2 * plan.peers.size());
  double *out = send_.data(), *in = recv_.data();
  for (std::size_t k = 0; k < plan.peers.size(); ++k) {
    const int peer = plan.peers[k];
    if (const int m = int(4 * plan.recvs[k].size()); m > 0) {
      requests.emplace_back();
      MPI_Irecv(in, m, MPI_DOUBLE, peer, 7, comm_, &requests.back());
      in += m;
    }
    if (const int m = int(4 * plan.sends[k].size()); m > 0) {
      requests.emplace_back();
      MPI_Isend(out, m, MPI_DOUBLE, peer, 7, comm_, &requests.back());
      out += m;
    }
  }
  wait_all(int(requests.size()), requests.data());
  unpack_recvs(plan, band, recv_.data(), F, outside);
}

bool MpiTeam::all_ok(bool ok) {
  return min_over_ranks(comm_, ok ? 1.0 : 0.0, 13) == 1.0;
}

double MpiTeam::max(double value) {
  return -min_over_ranks(comm_, -value, 14);
}

void MpiTeam::broadcast(std::vector<double>& values) {
  std::uint64_t n = values.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, 0, comm_);
  values.resize(std::size_t(n));
  MPI_Bcast(values.data(), int(n), MPI_DOUBLE, 0, comm_);
}

std::string MpiTeam::broadcast(const std::string& text) {
  std::uint64_t n = text.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, 0, comm_);
  std::string out = text;
  out.resize(std::size_t(n));
  MPI_Bcast(out.data(), int(n), MPI_CHAR, 0, comm_);
  return out;
}

namespace {

// A rank's outcome word in a gather: kOk, or 1 + the precedence of its failure.
constexpr double kOk = 0;

double outcome_word(std::exception_ptr failed, Failure& failure) {
  if (!failed) return kOk;
  failure = failure_of(failed);
  return 1 + failure.precedence;
}

// A rank other than 0 that failed: its error to rank 0, after the gather (tag 16).
void send_failure(const Failure& failure, MPI_Comm comm) {
  const std::string bytes = packed(failure);
  MPI_Send(bytes.data(), int(bytes.size()), MPI_CHAR, 0, 16, comm);
}

Failure receive_failure(int from, MPI_Comm comm) {
  MPI_Status status;
  MPI_Probe(from, 16, comm, &status);
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string bytes(std::size_t(count), '\0');
  MPI_Recv(bytes.data(), count, MPI_CHAR, from, 16, comm, MPI_STATUS_IGNORE);
  return unpacked(bytes);
}

}  // namespace

// Rank 0, after a gather that carried every rank's outcome word: returns when no rank failed,
// else takes every failed rank's error and reports the first (failure_key: as the agreement).
void MpiTeam::settle(const std::vector<double>& words, const Failure& own,
                     std::exception_ptr own_error) {
  int best = kNoFailureAt * size_, who = -1;
  Failure chosen;
  for (int r = 0; r < size_; ++r) {
    const double w = words[std::size_t(r)];
    if (w == kOk) continue;
    Failure f = r == 0 ? own : receive_failure(r, comm_);
    f.precedence = int(w) - 1;
    const int key = failure_key(&f, r, size_);
    if (key < best) best = key, who = r, chosen = f;
  }
  if (who >= 0) report(chosen, who, size_, own_error);
}

// A row's sums start at the leftmost block and go right; the rightmost block hands its side's
// flux of rows 0 and ny - 1 to the leftmost first (the outflow of those rows starts from it).
MpiTeam::RowSums MpiTeam::row_sums(const thinfsi::fluid::Solver& solver, double least,
                                   std::exception_ptr failed) {
  std::vector<double> acc(std::size_t(row_end() - row_begin()) * thinfsi::fluid::Solver::kRowSums,
                          0.0);
  std::vector<double> right = solver.right_edge_fluxes();
  const int first = rank_of(0, q_), last = rank_of(np_ - 1, q_);
  MPI_Request r[2];
  int requests = 0;
  if (np_ > 1 && rank_ == last)
    MPI_Isend(right.data(), 8, MPI_DOUBLE, first, 6, comm_, &r[requests++]);
  if (np_ > 1 && rank_ == first)
    MPI_Irecv(right.data(), 8, MPI_DOUBLE, last, 6, comm_, &r[requests++]);
  if (p_ > 0)
    MPI_Irecv(acc.data(), int(acc.size()), MPI_DOUBLE, rank_ - 1, 5, comm_, &r[requests++]);
  wait_all(requests, r);
  solver.continue_row_sums(acc, right);
  // Up the gather tree: the smallest `least`, the ranks that failed with their words, and the
  // rows in a RowTree (from the rightmost block of each row of blocks; rank order is row order,
  // rank q np_ + p being block (p, q)), which joins them into a few nodes on the way.
  Failure failure;
  const double word = outcome_word(failed, failure);
  thinfsi::fluid::RowTree tree(GatheredSums::kPerRow);
  if (p_ + 1 < np_) {
    MPI_Isend(acc.data(), int(acc.size()), MPI_DOUBLE, rank_ + 1, 5, comm_, &r[0]);
    wait_all(1, r);
  } else {
    const std::vector<double> rows = solver.finish_row_sums(acc);
    for (int j = row_begin(); j < row_end(); ++j)
      tree.add_row(j, rows.data() + std::size_t(j - row_begin()) * GatheredSums::kPerRow);
  }
  GatheredSums mine{least, {}, std::move(tree)};
  if (word != kOk) mine.failed = {double(rank_), word};
  const std::vector<double> all = tree_combine(comm_, mine.packed(), 10, join_packed);
  if (rank_ != 0) {
    if (failed) send_failure(failure, comm_);
    return {};
  }
  const GatheredSums got = GatheredSums::unpacked(all);
  if (got.rows.row_begin() != 0 || got.rows.row_end() != starts_.back())
    throw std::logic_error("fluid ranks: the row sums gathered rows [" +
                           std::to_string(got.rows.row_begin()) + ", " +
                           std::to_string(got.rows.row_end()) + ") for the grid's " +
                           std::to_string(starts_.back()) + " rows");
  std::vector<double> words(std::size_t(size_), kOk);
  for (std::size_t k = 0; k + 1 < got.failed.size(); k += 2) {
    const double who = got.failed[k];
    if (!(who >= 0 && who < size_))
      throw std::logic_error("fluid ranks: the row sums name rank " + std::to_string(who) +
                             " as failed, of " + std::to_string(size_));
    words[std::size_t(who)] = got.failed[k + 1];
  }
  RowSums sums{got.rows.sum(), got.least};
  settle(words, failure, failed);
  return sums;
}

// Each rank's items in item order go to rank 0 after a word that says whether the rank has
// them (kOk) or failed (and nothing after it); rank 0 deals them back into item order, or
// reports the first failure (settle).
std::vector<double> MpiTeam::gather_items(const std::vector<double>& mine,
                                          const std::vector<int>& owners, int per_item,
                                          std::exception_ptr failed) {
  Failure failure;
  std::vector<double> part{outcome_word(failed, failure)};
  if (!failed) part.insert(part.end(), mine.begin(), mine.end());
  const std::vector<double> all = tree_gather(comm_, std::move(part), 11);  // rank after rank
  if (rank_ != 0) {
    if (failed) send_failure(failure, comm_);
    return {};
  }
  const std::size_t per = std::size_t(per_item);
  std::vector<std::size_t> at(std::size_t(size_), 0);  // each rank's first number in `all`
  for (int r : owners)
    at[std::size_t(r)] += per;
  std::vector<double> words(std::size_t(size_), kOk);
  std::size_t next = 0;
  for (std::size_t r = 0; r < at.size(); ++r) {
    if (next >= all.size()) {
      next = all.size() + 1;  // (reported below)
      break;
    }
    const std::size_t count = at[r];
    words[r] = all[next++];
    at[r] = next;
    if (words[r] == kOk) next += count;
  }
  if (next != all.size())
    throw std::logic_error("fluid ranks: gathered " + std::to_string(all.size()) + " numbers for " +
                           std::to_string(owners.size()) + " items of " + std::to_string(per_item) +
                           " and a word of each of " + std::to_string(size_) + " ranks");
  settle(words, failure, failed);
  std::vector<double> ordered(owners.size() * per);
  for (std::size_t k = 0; k < owners.size(); ++k) {
    std::size_t& from = at[std::size_t(owners[k])];
    std::copy_n(all.data() + from, per, ordered.data() + k * per);
    from += per;
  }
  return ordered;
}

// A rank's stored interior cells: its block and the interior cells of its halo.
thinfsi::ghost::CellBox MpiTeam::stored(int r, int ng) const {
  const int p = r % np_, q = r / np_;
  return {std::max(0, cols_[std::size_t(p)] - ng),
          std::min(cols_.back(), cols_[std::size_t(p) + 1] + ng),
          std::max(0, starts_[std::size_t(q)] - ng),
          std::min(starts_.back(), starts_[std::size_t(q) + 1] + ng)};
}

namespace {
std::size_t cells_of(const thinfsi::ghost::CellBox& b) {
  return std::size_t(b.i1 - b.i0) * std::size_t(b.j1 - b.j0);
}
}  // namespace

// Each rank's block, packed row by row, goes to rank 0, which receives it in place in the
// grid's rows (a strided type per block): rank 0 holds the whole field once, nothing beside it.
std::vector<double> MpiTeam::gather_field(const std::vector<double>& mine) {
  const std::size_t nx = std::size_t(cols_.back()), ny = std::size_t(starts_.back());
  if (mine.size() != cells_of(owned(rank_, 0)))
    throw std::logic_error("gather_field: " + std::to_string(mine.size()) +
                           " numbers for a block of " + std::to_string(cells_of(owned(rank_, 0))) +
                           " cells");
  constexpr int kTag = 9;
  if (rank_ != 0) {
    MPI_Request request;
    MPI_Isend(mine.data(), int(mine.size()), MPI_DOUBLE, 0, kTag, comm_, &request);
    wait_all(1, &request);
    return {};
  }
  std::vector<double> whole(nx * ny);
  std::vector<MPI_Request> requests;
  std::vector<MPI_Datatype> types;
  requests.reserve(std::size_t(size_)), types.reserve(std::size_t(size_));
  for (int r = 0; r < size_; ++r) {
    const thinfsi::ghost::CellBox b = owned(r, 0);
    double* at = whole.data() + std::size_t(b.j0) * nx + std::size_t(b.i0);
    const int width = b.i1 - b.i0, rows = b.j1 - b.j0;
    if (r == 0) {
      for (int j = 0; j < rows; ++j)
        std::copy_n(mine.data() + std::size_t(j) * std::size_t(width), width,
                    at + std::size_t(j) * nx);
      continue;
    }
    MPI_Datatype block;
    MPI_Type_vector(rows, width, int(nx), MPI_DOUBLE, &block);
    MPI_Type_commit(&block);
    types.push_back(block);
    requests.emplace_back();
    MPI_Irecv(at, 1, block, r, kTag, comm_, &requests.back());
  }
  wait_all(int(requests.size()), requests.data());
  for (MPI_Datatype& t : types)
    MPI_Type_free(&t);
  return whole;
}

// Rank 0 packs each rank's stored interior cells row by row; each rank puts them in place.
void MpiTeam::scatter_state(const std::array<std::vector<double>, 4>& whole,
                            thinfsi::fluid::Field4& U) {
  const thinfsi::fluid::Extent& e = U.ext;
  const std::size_t n = static_cast<std::size_t>(size_);
  const std::size_t nx = std::size_t(cols_.back());
  const int ng = e.ng;
  std::vector<int> counts(n), displs(n);
  std::size_t total = 0;
  for (int r = 0; r < size_; ++r) {
    counts[std::size_t(r)] = rank_ == 0 ? int(cells_of(stored(r, ng))) : 0;
    displs[std::size_t(r)] = int(total), total += std::size_t(counts[std::size_t(r)]);
  }
  const thinfsi::ghost::CellBox mine = stored(rank_, ng);
  std::vector<double> all(total), recv(cells_of(mine));
  for (int k = 0; k < 4; ++k) {
    if (rank_ == 0)
      for (int r = 0; r < size_; ++r) {
        const thinfsi::ghost::CellBox b = stored(r, ng);
        double* out = all.data() + displs[std::size_t(r)];
        const double* w = whole[std::size_t(k)].data();
        for (int j = b.j0; j < b.j1; ++j, out += b.i1 - b.i0)
          std::copy_n(w + std::size_t(j) * nx + std::size_t(b.i0), b.i1 - b.i0, out);
      }
    MPI_Scatterv(all.data(), counts.data(), displs.data(), MPI_DOUBLE, recv.data(),
                 int(recv.size()), MPI_DOUBLE, 0, comm_);
    const double* in = recv.data();
    for (int j = mine.j0; j < mine.j1; ++j, in += mine.i1 - mine.i0)
      std::copy(in, in + (mine.i1 - mine.i0), U[k] + e.idx(mine.i0, j));
  }
}

}  // namespace thinfsi::fluid_parallel
