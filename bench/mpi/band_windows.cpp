// bench_band_windows: the band windows that the fluid's ranks would build for a rod of a given
// shape, from the ghost fluid's own code (GhostFluid::place on a solver that stores one block), so
// that the cost model (bench/mpi/cost_model.py --windows) can take each rank's band work as it is
// rather than from its formula for a straight rod at one angle.
//
//   bench_band_windows --process-grid PxQ [--nx NX --ny NY --lx LX --ly LY] [--thickness H]
//                      (--rod FILE.csv | --angle DEG) [--repeats R] [--rank R]
//
// The grid defaults to the paper's domain at 10^8 cells (7354 x 13 576 cells on 5.2 m x 9.6 m).
// --rod: the rod's nodes, a structure output's `x,y,...` CSV (out_NNNNN.structure.csv, whose
// lines starting with '#' are skipped) or any CSV whose first two columns are x and y; --angle:
// the paper's 1 m rod through (2, 4.8) at DEG degrees to the vertical. For each rank whose block
// the rod's band reaches it prints a CSV line: the rank's block, the cells of its band window,
// those the block does not store (they come from other ranks each stage), the cells whose
// residuals it corrects, the ghost values each extrapolation solves (the closure of what the block
// reads, GhostFluid::extrapolated_cells), and the CPU seconds of one build of the window
// (GhostFluid's construction), of one extrapolation of it (refresh) and of one move of the rod by a
// third of a cell (move_rod, a step's rebuild), the fastest of --repeats (default 3); --rank: that
// rank only. Then its band exchange each stage (fluid_parallel::make_band_plan, as
// MpiTeam::share_band makes it): the ranks it sends band cells to or takes them from, the cells it
// sends (one for each window that holds it) and takes, the CPU seconds of making that plan
// (once a move) and of a share's packing and unpacking (four a step), all -1 with --rank (the other
// ranks' windows are not built); last, the CPU seconds of a refresh that brings the last one's
// bits (a step's first stage: a gather, no extrapolation). The rod file's comment lines follow the
// first line, each after "# rod file: ". Exit 2 on bad input.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "band_plan.hpp"
#include "common/cli.hpp"
#include "fluid/solver.hpp"
#include "ghost/ghost_fluid.hpp"
#include "mpi_session.hpp"
#include "mpi_team.hpp"

namespace {

using thinfsi::ghost::Rod;
using thinfsi::ghost::Vec2;

struct Args {
  int p = 0, q = 0, nx = 7354, ny = 13576, repeats = 3, only = -1;
  double lx = 5.2, ly = 9.6, thickness = 0.003, angle = 0;
  std::string rod_file;
  bool has_angle = false;
};

Args parse(int argc, char** argv) {
  namespace cli = thinfsi::common::cli;
  Args a;
  std::string grid;
  CLI::App app{"The band windows of the fluid's ranks for a rod of a given shape (CSV on stdout)",
               "bench_band_windows"};
  cli::standard(app);
  app.add_option("--process-grid", grid, "P x Q ranks")->required()->type_name("PxQ");
  app.add_option("--nx", a.nx, "Cells along x (default 7354)")->check(cli::at_least(1));
  app.add_option("--ny", a.ny, "Cells along y (default 13576)")->check(cli::at_least(1));
  app.add_option("--lx", a.lx, "Domain length [m] (default 5.2)")->check(CLI::PositiveNumber);
  app.add_option("--ly", a.ly, "Domain height [m] (default 9.6)")->check(CLI::PositiveNumber);
  app.add_option("--thickness", a.thickness, "The rod's thickness h_s [m] (default 0.003)")
      ->check(cli::at_least(0));
  auto* rod = app.add_option("--rod", a.rod_file, "The rod's nodes: a CSV whose columns start x,y")
                  ->type_name("FILE.csv");
  auto* angle = app.add_option("--angle", a.angle, "The paper's rod, DEG degrees from the vertical")
                    ->type_name("DEG");
  rod->excludes(angle);
  app.add_option("--repeats", a.repeats, "Each time the fastest of R (default 3)")
      ->check(cli::at_least(1));
  app.add_option("--rank", a.only, "Only this rank's window (to profile it; default every rank's)")
      ->check(cli::at_least(0));
  cli::parse(app, argc, argv);
  a.has_angle = angle->count() > 0;
  if (a.rod_file.empty() && !a.has_angle) cli::fail(app, "give --rod FILE.csv or --angle DEG");
  try {
    const std::array<int, 2> pq = thinfsi::fluid_parallel::parse_process_grid(grid);
    a.p = pq[0], a.q = pq[1];
  } catch (const std::invalid_argument& e) {
    cli::fail(app, e.what());
  }
  if (a.p < 1 || a.q < 1) cli::fail(app, "--process-grid " + grid + ": P and Q must be >= 1");
  if (a.only >= a.p * a.q)
    cli::fail(app, "--rank " + std::to_string(a.only) + ": the process grid " + grid +
                       " has ranks 0 to " + std::to_string(a.p * a.q - 1));
  return a;
}

// The rod, and into `notes` the comment lines of its file (a structure output's "# t = T, step
// N", which bench/mpi/cost_model.py weighs the run's shapes by).
Rod read_rod(const Args& a, std::vector<std::string>& notes) {
  Rod rod;
  rod.thickness = a.thickness;
  if (a.has_angle) {  // the paper's rod, 1 m through (2, 4.8), tilted from the vertical
    const double t = a.angle * M_PI / 180, n = 50;
    for (int k = 0; k <= n; ++k) {
      const double s = k / n - 0.5;
      rod.points.push_back({2 + s * std::sin(t), 4.8 + s * std::cos(t)});
    }
    return rod;
  }
  std::ifstream in(a.rod_file);
  if (!in) throw std::invalid_argument("--rod: cannot read '" + a.rod_file + "'");
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line[0] == '#') notes.push_back(line);
    if (line.empty() || line[0] == '#') continue;
    std::istringstream cols(line);
    std::string x, y;
    std::getline(cols, x, ','), std::getline(cols, y, ',');
    char* end = nullptr;
    const double vx = std::strtod(x.c_str(), &end);
    if (end == x.c_str()) continue;  // the header
    const double vy = std::strtod(y.c_str(), &end);
    if (y.empty() || *end != '\0' || !std::isfinite(vx) || !std::isfinite(vy))
      throw std::invalid_argument(a.rod_file + ":" + std::to_string(n) + ": '" + line +
                                  "' does not start with two numbers x,y");
    rod.points.push_back({vx, vy});
  }
  rod.check();
  return rod;
}

double seconds_of(int repeats, const auto& f) {
  double best = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  Rod rod;
  std::vector<std::string> notes;
  try {
    a = parse(argc, argv);
    rod = read_rod(a, notes);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_band_windows: %s\n", e.what());
    return 2;
  }
  namespace fl = thinfsi::fluid;
  const fl::Grid grid{a.nx, a.ny, 0.0, 0.0, a.lx / a.nx, a.ly / a.ny};
  std::vector<int> cols, rows;
  try {
    cols = thinfsi::fluid_parallel::row_starts(a.nx, a.p, fl::kHalo, "x");
    rows = thinfsi::fluid_parallel::row_starts(a.ny, a.q, fl::kHalo, "y");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_band_windows: %s\n", e.what());
    return 2;
  }
  // The blocks the rod's band may reach: its bounding box and the band's width.
  const double reach = 0.5 * rod.thickness + 8 * std::max(grid.dx, grid.dy);
  double x0 = 1e30, x1 = -1e30, y0 = 1e30, y1 = -1e30;
  for (const Vec2& v : rod.points)
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  fl::SolverOptions options;
  options.threads = 1;
  std::printf("# %d x %d cells, %d x %d ranks, rod of %zu points, thickness %g m\n", a.nx, a.ny,
              a.p, a.q, rod.points.size(), rod.thickness);
  for (const std::string& note : notes)
    std::printf("# rod file: %s\n", note.c_str() + 1 + (note.size() > 1 && note[1] == ' '));
  std::printf(
      "rank,i0,i1,j0,j1,window_cells,not_stored,corrected,extrapolated,build_s,extrapolate_s,"
      "move_s,peers,sent,received,plan_s,pack_s,regather_s\n");
  // Each rank's line waits for the others' windows: its exchange plan (MpiTeam::share_band) needs
  // them. A rank the rod's band does not reach keeps an empty window here (its band has no cell).
  struct Line {
    int rank;
    thinfsi::ghost::Band band;
    fl::Extent block;
    std::string text;
    double regather;
  };
  std::vector<Line> lines;
  std::vector<thinfsi::ghost::CellBox> windows(std::size_t(a.p) * std::size_t(a.q));
  for (int bq = 0; bq < a.q; ++bq)
    for (int bp = 0; bp < a.p; ++bp) {
      if (a.only >= 0 && bq * a.p + bp != a.only) continue;
      const int i0 = cols[std::size_t(bp)], i1 = cols[std::size_t(bp) + 1];
      const int j0 = rows[std::size_t(bq)], j1 = rows[std::size_t(bq) + 1];
      if (grid.x0 + i1 * grid.dx < x0 - reach || grid.x0 + i0 * grid.dx > x1 + reach ||
          grid.y0 + j1 * grid.dy < y0 - reach || grid.y0 + j0 * grid.dy > y1 + reach)
        continue;
      const fl::Extent block = fl::Extent::block(a.nx, a.ny, fl::kHalo, i0, i1, j0, j1);
      fl::Solver solver(grid, fl::Gas{}, fl::Boundaries{}, options, block);
      solver.set_initial([](double, double) { return fl::Primitive{1.0, 0.5, 0.0, 1.0}; });
      std::unique_ptr<thinfsi::ghost::GhostFluid> ghost;
      const double build = seconds_of(
          a.repeats, [&] { ghost = std::make_unique<thinfsi::ghost::GhostFluid>(solver, rod); });
      const thinfsi::ghost::Band& band = ghost->band();
      std::size_t outside = 0;
      for (const thinfsi::ghost::BandCell& c : band.cells())
        outside += !block.stores(c.i, c.j);
      // 4 numbers a band cell, in band order; those of the cells the block does not store are the
      // uniform state, as other ranks would send them
      const auto share = [&] {
        std::vector<double>& values = ghost->outside_values();
        values.assign(4 * ghost->band().size(), 0.0);
        for (std::size_t k = 0; k < ghost->band().size(); ++k)
          values[4 * k] = 1.0, values[4 * k + 1] = 0.5, values[4 * k + 3] = 2.5 + 0.125;
      };
      share();
      // An extrapolation: two flows that differ in one band cell by a part in 10^12, in turn, so
      // that each refresh brings new bits; a regather: the same flow again (a step's first
      // stage), which extrapolates nothing.
      fl::Field4 other = solver.state();
      for (const thinfsi::ghost::BandCell& c : band.cells())
        if (block.stores(c.i, c.j)) {
          other[3][other.ext.idx(c.i, c.j)] *= 1 + 1e-12;
          break;
        }
      bool second = false;
      const double extrapolate = seconds_of(a.repeats, [&] {
        ghost->refresh(second ? other : solver.state());
        second = !second;
      });
      ghost->refresh(solver.state());
      const double regather = seconds_of(a.repeats, [&] { ghost->refresh(solver.state()); });
      // A step's move: the rod a third of a cell to the right and back, each move timed.
      Rod moved = rod;
      for (Vec2& v : moved.points)
        v.x += grid.dx / 3;
      const double move = seconds_of(a.repeats,
                                     [&] {
                                       ghost->move_rod(moved, solver.state());
                                       share();
                                       ghost->move_rod(rod, solver.state());
                                       share();
                                     }) /
                          2;
      char text[256];
      std::snprintf(text, sizeof text, "%d,%d,%d,%d,%d,%zu,%zu,%zu,%zu,%.3e,%.3e,%.3e",
                    bq * a.p + bp, i0, i1, j0, j1, band.size(), outside, ghost->corrected_cells(),
                    ghost->extrapolated_cells(), build, extrapolate, move);
      windows[std::size_t(bq * a.p + bp)] = band.window();
      lines.push_back({bq * a.p + bp, band, block, text, regather});
    }
  const thinfsi::fluid_parallel::BlockLayout blocks(cols, rows);
  for (const Line& l : lines) {
    if (a.only >= 0) {  // the other ranks' windows were not built
      std::printf("%s,-1,-1,-1,-1,-1,%.3e\n", l.text.c_str(), l.regather);
      continue;
    }
    thinfsi::fluid_parallel::BandPlan plan;
    const double made = seconds_of(a.repeats, [&] {
      plan = thinfsi::fluid_parallel::make_band_plan(l.band, l.rank, blocks, fl::kHalo, windows);
    });
    std::size_t peers = 0;  // those it sends to or takes from
    for (std::size_t k = 0; k < plan.peers.size(); ++k)
      peers += !plan.sends[k].empty() || !plan.recvs[k].empty();
    // a share's own work: the values it sends packed, those it took put in place
    fl::Field4 field(l.block);
    std::vector<double> out, outside, in(4 * plan.received(), 1.0);
    const double packed = seconds_of(a.repeats, [&] {
      thinfsi::fluid_parallel::pack_sends(plan, l.band, field, out);
      thinfsi::fluid_parallel::unpack_recvs(plan, l.band, in.data(), field, outside);
    });
    std::printf("%s,%zu,%zu,%zu,%.3e,%.3e,%.3e\n", l.text.c_str(), peers, plan.sent(),
                plan.received(), made, packed, l.regather);
  }
  return 0;
}
