// plate_run: supersonic flow (Mach 1.8 by default) past a fixed thin plate (docs/method.md 4.1)
// with the ghost fluid method, run to a steady state; writes the profiles and the face pressures
// as CSV. Past the detachment angle there is no exact reference: it says so at the start, starts
// from the free stream and reports the exact values as nan.
//
//   plate_run --alpha 18 --nx 170 --ny 100 --flux roe --tol 1e-3 --out runs/plate_18_170
//   (plate_run --help lists every option; with no option at all it prints the usage, exit 2)
//
// Files in --out: summary.csv (one row), profile_<name>.csv (x, p, p_exact, covered),
// faces.csv (s, p_windward, p_leeward, exact values, the samples without the tip treatment, and
// with --average-from their time means, mean_*; nan without),
// history.csv (t, lift and the plateaus every check).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include "common/cli.hpp"
#include "ghost/ghost_fluid.hpp"
#include "ghost/plate.hpp"

namespace {

// The plate's options into `s` and `out`. With no argument at all it prints the usage and exits 2
// rather than starting a run of minutes that nobody asked for.
void parse(int argc, char** argv, thinfsi::ghost::PlateSetup& s, std::string& out) {
  CLI::App app{
      "Supersonic flow past a fixed thin plate with the ghost fluid method, run to a steady "
      "state; prints the lift and plateau pressures against the exact values and, with "
      "--out, writes the profiles and face pressures as CSV.",
      "plate_run"};
  thinfsi::common::cli::standard(app);
  app.option_defaults()->always_capture_default();
  app.add_option("--alpha", s.alpha_deg, "Angle of attack in degrees; negative: nose down")
      ->type_name("DEG")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            std::size_t used = 0;
            double a = 0;
            try {
              a = std::stod(v, &used);
            } catch (const std::exception&) {
              used = 0;
            }
            if (used == 0 || used != v.size() || !(std::abs(a) <= 45))
              return "must be an angle in degrees between -45 and 45 (the plate's ends stay "
                     "inside [0, 1] in y); got '" +
                     v + "'";
            return "";
          },
          "-45..45"));
  app.add_option("--mach", s.mach, "Free-stream Mach number (supersonic)")
      ->type_name("M")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            std::size_t used = 0;
            double m = 0;
            try {
              m = std::stod(v, &used);
            } catch (const std::exception&) {
              used = 0;
            }
            if (used == 0 || used != v.size() || !(m > 1 && m <= 20))
              return "must be a supersonic Mach number, above 1 and at most 20 (the inflow is "
                     "fixed on the left, the other sides extrapolated); got '" +
                     v + "'";
            return "";
          },
          "M > 1"));
  app.add_option("--nx", s.nx, "Cells along x on [0, 1.7]")
      ->check(thinfsi::common::cli::at_least(1));
  app.add_option("--ny", s.ny, "Cells along y on [0, 1]")->check(thinfsi::common::cli::at_least(1));
  std::string flux(thinfsi::fluid::flux_name(s.flux));
  app.add_option("--flux", flux, "Numerical flux: efm, godunov, roe or hllc")
      ->check(
          thinfsi::common::cli::parsed_by(thinfsi::fluid::parse_flux_kind, "efm|godunov|roe|hllc"));
  std::string limiter(thinfsi::fluid::limiter_name(s.limiter));
  app.add_option("--limiter", limiter,
                 "The MUSCL slopes' limiter: van_leer (the paper's), mc or koren "
                 "(docs/fluid.md, \"Limiters\")")
      ->check(thinfsi::common::cli::parsed_by(thinfsi::fluid::parse_limiter, "van_leer|mc|koren"));
  app.add_option("--tol", s.tol, "Steady when the lift's relative change per unit time is below")
      ->check(thinfsi::common::cli::at_least(0));
  app.add_option("--thickness", s.thickness_cells, "Plate thickness in cells")
      ->type_name("CELLS")
      ->check(thinfsi::common::cli::at_least(0));
  app.add_option("--max-time", s.max_time, "Stop at this time if not steady")
      ->type_name("T")
      ->check(thinfsi::common::cli::at_least(0));
  app.add_option("--average-from", s.average_from,
                 "Also the time means of the lift and the face pressures over the checks from "
                 "this time on (summary.csv: lift_mean; faces.csv: mean_*), for a flow that does "
                 "not settle (docs/validation.md, \"The windward shock's limit cycle\")")
      ->type_name("T")
      ->check(thinfsi::common::cli::at_least(0));
  app.add_option("--threads", s.threads, "OpenMP threads (0: all cores)")
      ->check(thinfsi::common::cli::at_least(0));
  app.add_option("--cfl", s.cfl, "CFL number")->check(thinfsi::common::cli::at_least(0));
  std::string start = s.exact_start ? "exact" : "uniform";
  app.add_option("--start", start,
                 "Initial state: the exact leading-edge waves, or the free stream everywhere")
      ->check(CLI::IsMember({"exact", "uniform"}));
  app.add_option("--extra-below", s.extra_below, "Extra rows below y = 0 (docs/validation.md)")
      ->type_name("ROWS")
      ->check(thinfsi::common::cli::at_least(0));
  app.add_option("--shift-y", s.shift_y, "Move the plate up by this many cells")
      ->type_name("CELLS");
  app.add_option("--ghost-order", s.ghost_order,
                 "Ghost values: 1 constant along the normal (the paper), 2 linear with the tip "
                 "treatment of the load")
      ->check(CLI::IsMember({1, 2}));
  // The tip options: CELLS, -1 for the order's own (0 with order 1, `order2` with order 2).
  auto tip_option = [&](const char* name, double& value, const std::string& what, double order2) {
    app.add_option(name, value,
                   what + " (-1: 0 with order 1, " + std::to_string(int(order2)) + " with order 2)")
        ->type_name("CELLS")
        ->check(thinfsi::common::cli::at_least(-1));
  };
  tip_option("--tip-cells", s.tip_cells, "Tip treatment of the load over this many cells",
             thinfsi::ghost::kTipCells);
  tip_option("--tip-growth", s.tip_growth_cells,
             "The tip window's cells added per halving of h below 50 cells along the rod",
             thinfsi::ghost::kTipGrowthCells);
  app.add_option("--tip-power", s.tip_growth_power,
                 "The tip window: --tip-cells times (n / 50)^P cells on a rod of n > 50 cells (-1: "
                 "0 with order 1, 0.5 with order 2; 0 and --tip-growth 4: the law before "
                 "2026-12-18)")
      ->type_name("P")
      ->check(thinfsi::common::cli::at_least(-1));
  tip_option("--tip-constant", s.tip_constant_cells,
             "Order 2: the constant ghost values of order 1 within this many cells of a tip",
             thinfsi::ghost::kTipCells);
  app.add_option("--refine-levels", s.refinement.levels,
                 "Refined levels around each tip, spacing h / 2^k (0: none; -1: as many as keep " +
                     std::to_string(int(s.refinement.min_cells)) +
                     " cells of a level in its half-width). Only the steady state counts: the "
                     "levels step locally")
      ->type_name("K")
      ->check(thinfsi::common::cli::at_least(-1));
  app.add_option("--refine-size", s.refinement.size,
                 "Half-width of level 1's square around each tip, in chords")
      ->type_name("D")
      ->check(CLI::PositiveNumber);
  app.add_option("--refine-shrink", s.refinement.shrink,
                 "Each level's half-width over the next one's (4: the spacing goes like the "
                 "square root of the distance from the tip)")
      ->check(thinfsi::common::cli::at_least(2));
  std::vector<double> refine_at;  // read below, once CLI11 has parsed into it
  app.add_option("--refine-at", refine_at,
                 "Centre the levels' squares at X Y instead of the two tips (an experiment: "
                 "docs/validation.md, \"Refinement at the tips\")")
      ->type_name("X Y")
      ->expected(2);
  app.add_flag(
      "--aligned", s.aligned,
      "Turn the plate and the stream by alpha: the plate along the grid line y = 0.5, "
      "the stream at alpha (a diagnostic; docs/validation.md, \"The plate along the grid\")");
  app.add_flag("--reverse-nodes", s.reverse_nodes,
               "Give the rod from the trailing edge to the leading edge (the same plate)");
  app.add_option("--out", out,
                 "Write summary.csv, profile_*.csv, faces.csv, field.csv and "
                 "history.csv here (default: print the summary line only)")
      ->type_name("DIR");
  app.footer(
      "Example: plate_run --alpha 18 --nx 170 --ny 100 --flux roe --tol 1e-3 --out "
      "runs/plate_18_170\nExit status: 0 done, 2 bad input, 3 the run failed (e.g. a "
      "non-physical state).");
  if (argc <= 1) {
    std::cerr << app.help() << "\n";
    thinfsi::common::cli::fail(app,
                               "no options given: a run takes minutes, say which one (every option "
                               "has a default, e.g. plate_run --alpha 18 --out runs/plate_18)");
  }
  thinfsi::common::cli::parse(app, argc, argv);
  s.flux = thinfsi::fluid::parse_flux_kind(flux);
  s.limiter = thinfsi::fluid::parse_limiter(limiter);
  s.exact_start = start == "exact";
  if (refine_at.size() == 2) s.refinement.centres = {{refine_at[0], refine_at[1]}};
}

}  // namespace

int main(int argc, char** argv) {
  thinfsi::ghost::PlateSetup s;
  std::string out;
  parse(argc, argv, s, out);
  const thinfsi::fluid::PlateReference ref = thinfsi::ghost::plate_reference_of(s);
  if (!ref.attached)
    std::fprintf(stderr,
                 "plate_run: no attached-shock reference: %s; the run starts from the free "
                 "stream and reports the exact values as nan\n",
                 ref.reason.c_str());
  // history.csv is written as the run goes (a run stopped early keeps its history so far)
  std::ofstream history;
  if (!out.empty()) {
    std::filesystem::create_directories(out);
    history.open(out + "/history.csv");
    if (!history) {
      std::fprintf(stderr, "plate_run: cannot write %s/history.csv: check --out\n", out.c_str());
      return 2;
    }
    history.precision(10);
    history << "t,lift,p_windward,p_leeward" << std::endl;
    s.on_check = [&history](double t, double lift, double pw, double pl) {
      history << t << ',' << lift << ',' << pw << ',' << pl << std::endl;
    };
  }
  thinfsi::ghost::PlateResult r;
  try {
    r = thinfsi::ghost::run_plate(s);
  } catch (const std::invalid_argument& e) {  // the setup's, before the run starts
    std::fprintf(stderr, "plate_run: bad input: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plate_run: the run at alpha %g, Mach %g on %dx%d failed: %s\n",
                 s.alpha_deg, s.mach, s.nx, s.ny, e.what());
    return 3;
  }
  std::printf(
      "alpha %.1f Mach %.3g grid %dx%d flux %s limiter %s: lift %.5f (exact %.5f, error %.3f %%), "
      "p_w %.4f "
      "(exact %.4f), p_l %.4f (exact %.4f), t %.3f, %ld steps, rate %.2e (%s, tol %.1e), %.1f s\n",
      s.alpha_deg, s.mach, s.nx, s.ny, std::string(thinfsi::fluid::flux_name(s.flux)).c_str(),
      thinfsi::fluid::limiter_name(s.limiter), r.lift, r.lift_exact, r.lift_error_pct, r.p_windward,
      r.exact.p_windward, r.p_leeward, r.exact.p_leeward, r.time, r.steps, r.rate,
      r.steady ? "steady" : "max_time", s.tol, r.wall_seconds);
  if (s.average_from >= 0)
    std::printf("time mean over %d checks from t = %g: lift %.6f (signed error %+.4f %%)\n",
                r.averaged_checks, s.average_from, r.lift_mean,
                100.0 * (r.lift_mean - r.lift_exact) / std::abs(r.lift_exact));
  if (r.levels > 0)
    std::printf("refined: %d levels around each tip, finest spacing %.4g, %zu cells in patches\n",
                r.levels, r.finest_h, r.refined_cells);
  if (out.empty()) return 0;
  std::filesystem::create_directories(out);
  {
    std::ofstream f(out + "/summary.csv");
    f << "alpha,nx,ny,flux,thickness_cells,lift,lift_exact,lift_error_pct,p_windward,"
         "p_windward_exact,p_leeward,p_leeward_exact,time,steps,rate,tol,steady,wall_s,band_s,"
         "mach,exact_reference,ghost_order,tip_cells,tip_window_cells,levels,finest_h,refined_"
         "cells,average_from,averaged_checks,lift_mean,p_windward_mean,p_leeward_mean\n";
    f.precision(10);
    f << s.alpha_deg << ',' << s.nx << ',' << s.ny << ',' << thinfsi::fluid::flux_name(s.flux)
      << ',' << s.thickness_cells << ',' << r.lift << ',' << r.lift_exact << ',' << r.lift_error_pct
      << ',' << r.p_windward << ',' << r.exact.p_windward << ',' << r.p_leeward << ','
      << r.exact.p_leeward << ',' << r.time << ',' << r.steps << ',' << r.rate << ',' << s.tol
      << ',' << (r.steady ? 1 : 0) << ',' << r.wall_seconds << ',' << r.band_seconds << ','
      << s.mach << ',' << (r.exact.attached ? 1 : 0) << ',' << s.ghost_order << ',' << s.tip_cells
      << ',' << r.tip_window_cells << ',' << r.levels << ',' << r.finest_h << ',' << r.refined_cells
      << ',' << s.average_from << ',' << r.averaged_checks << ',' << r.lift_mean << ','
      << r.p_windward_mean << ',' << r.p_leeward_mean << '\n';
  }
  for (const thinfsi::ghost::Profile& p : r.profiles) {
    std::ofstream f(out + "/profile_" + p.name + ".csv");
    f.precision(10);
    f << "x,p,p_exact,covered,y\n";
    for (std::size_t i = 0; i < p.x.size(); ++i)
      f << p.x[i] << ',' << p.p[i] << ',' << p.p_exact[i] << ',' << p.covered[i] << ',' << p.y
        << '\n';
  }
  {
    std::ofstream f(out + "/faces.csv");
    f.precision(10);
    f << "s,p_windward,p_leeward,p_windward_exact,p_leeward_exact,sample_windward,sample_leeward,"
         "level,mean_p_windward,mean_p_leeward,mean_sample_windward,mean_sample_leeward\n";
    const bool means = r.averaged_checks > 0;
    auto mean_of = [means](const std::vector<double>& v, std::size_t i) {
      return means ? v[i] : std::nan("");
    };
    for (std::size_t i = 0; i < r.face_s.size(); ++i)
      f << r.face_s[i] << ',' << r.face_p_windward[i] << ',' << r.face_p_leeward[i] << ','
        << r.exact.p_windward << ',' << r.exact.p_leeward << ',' << r.face_sample_windward[i] << ','
        << r.face_sample_leeward[i] << ',' << r.face_level[i] << ','
        << mean_of(r.face_mean_p_windward, i) << ',' << mean_of(r.face_mean_p_leeward, i) << ','
        << mean_of(r.face_mean_sample_windward, i) << ',' << mean_of(r.face_mean_sample_leeward, i)
        << '\n';
  }
  {
    std::ofstream f(out + "/field.csv");
    f.precision(6);
    f << "i,j,p,mach\n";
    for (int j = 0; j < s.ny + s.extra_below; ++j)
      for (int i = 0; i < s.nx; ++i) {
        const std::size_t n = std::size_t(j) * std::size_t(s.nx) + std::size_t(i);
        f << i << ',' << j - s.extra_below << ',' << r.field_p[n] << ',' << r.field_mach[n] << '\n';
      }
  }
  return 0;
}
