// plate_run: Mach 1.8 flow past a fixed thin plate (docs/method.md 4.1) with the ghost fluid
// method, run to a steady state; writes the profiles and the face pressures as CSV.
//
//   plate_run --alpha 18 --nx 170 --ny 100 --flux roe --tol 1e-3 --out runs/plate_18_170
//   (plate_run --help lists every option; with no option at all it prints the usage, exit 2)
//
// Files in --out: summary.csv (one row), profile_<name>.csv (x, p, p_exact, covered),
// faces.csv (s, p_windward, p_leeward, exact values), history.csv (t, lift).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "common/cli.hpp"
#include "ghost/plate.hpp"

namespace {

// The plate's options into `s` and `out`. With no argument at all it prints the usage and exits 2
// rather than starting a run of minutes that nobody asked for.
void parse(int argc, char** argv, thinfsi::ghost::PlateSetup& s, std::string& out) {
  CLI::App app{
      "Mach 1.8 flow past a fixed thin plate with the ghost fluid method, run to a steady "
      "state; prints the lift and plateau pressures against the exact values and, with "
      "--out, writes the profiles and face pressures as CSV.",
      "plate_run"};
  thinfsi::common::cli::standard(app);
  app.option_defaults()->always_capture_default();
  app.add_option("--alpha", s.alpha_deg, "Angle of attack in degrees")->type_name("DEG");
  app.add_option("--nx", s.nx, "Cells along x on [0, 1.7]")
      ->check(thinfsi::common::cli::at_least(1));
  app.add_option("--ny", s.ny, "Cells along y on [0, 1]")->check(thinfsi::common::cli::at_least(1));
  std::string flux(thinfsi::fluid::flux_name(s.flux));
  app.add_option("--flux", flux, "Numerical flux: efm, godunov, roe or hllc")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            try {
              (void)thinfsi::fluid::parse_flux_kind(v);
            } catch (const std::invalid_argument& e) {
              return e.what();
            }
            return "";
          },
          "efm|godunov|roe|hllc"));
  app.add_option("--tol", s.tol, "Steady when the lift's relative change per unit time is below")
      ->check(thinfsi::common::cli::at_least(0));
  app.add_option("--thickness", s.thickness_cells, "Plate thickness in cells")
      ->type_name("CELLS")
      ->check(thinfsi::common::cli::at_least(0));
  app.add_option("--max-time", s.max_time, "Stop at this time if not steady")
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
  app.add_option("--out", out,
                 "Write summary.csv, profile_*.csv, faces.csv, field.csv and "
                 "history.csv here (default: print the summary line only)")
      ->type_name("DIR");
  app.footer(
      "Example: plate_run --alpha 18 --nx 170 --ny 100 --flux roe --tol 1e-3 --out "
      "runs/plate_18_170\nExit status: 0 done, 2 bad input.");
  if (argc <= 1) {
    std::cerr << app.help() << "\n";
    thinfsi::common::cli::fail(app,
                               "no options given: a run takes minutes, say which one (every option "
                               "has a default, e.g. plate_run --alpha 18 --out runs/plate_18)");
  }
  thinfsi::common::cli::parse(app, argc, argv);
  s.flux = thinfsi::fluid::parse_flux_kind(flux);
  s.exact_start = start == "exact";
}

}  // namespace

int main(int argc, char** argv) {
  thinfsi::ghost::PlateSetup s;
  std::string out;
  parse(argc, argv, s, out);
  const thinfsi::ghost::PlateResult r = thinfsi::ghost::run_plate(s);
  std::printf(
      "alpha %.1f grid %dx%d flux %s: lift %.5f (exact %.5f, error %.3f %%), p_w %.4f (exact "
      "%.4f), p_l %.4f (exact %.4f), t %.3f, %ld steps, rate %.2e (%s, tol %.1e), %.1f s\n",
      s.alpha_deg, s.nx, s.ny, std::string(thinfsi::fluid::flux_name(s.flux)).c_str(), r.lift,
      r.lift_exact, r.lift_error_pct, r.p_windward, r.exact.p_windward, r.p_leeward,
      r.exact.p_leeward, r.time, r.steps, r.rate, r.steady ? "steady" : "max_time", s.tol,
      r.wall_seconds);
  if (out.empty()) return 0;
  std::filesystem::create_directories(out);
  {
    std::ofstream f(out + "/summary.csv");
    f << "alpha,nx,ny,flux,thickness_cells,lift,lift_exact,lift_error_pct,p_windward,"
         "p_windward_exact,p_leeward,p_leeward_exact,time,steps,rate,tol,steady,wall_s,band_s\n";
    f.precision(10);
    f << s.alpha_deg << ',' << s.nx << ',' << s.ny << ',' << thinfsi::fluid::flux_name(s.flux)
      << ',' << s.thickness_cells << ',' << r.lift << ',' << r.lift_exact << ',' << r.lift_error_pct
      << ',' << r.p_windward << ',' << r.exact.p_windward << ',' << r.p_leeward << ','
      << r.exact.p_leeward << ',' << r.time << ',' << r.steps << ',' << r.rate << ',' << s.tol
      << ',' << (r.steady ? 1 : 0) << ',' << r.wall_seconds << ',' << r.band_seconds << '\n';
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
    f << "s,p_windward,p_leeward,p_windward_exact,p_leeward_exact\n";
    for (std::size_t i = 0; i < r.face_s.size(); ++i)
      f << r.face_s[i] << ',' << r.face_p_windward[i] << ',' << r.face_p_leeward[i] << ','
        << r.exact.p_windward << ',' << r.exact.p_leeward << '\n';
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
  {
    std::ofstream f(out + "/history.csv");
    f.precision(10);
    f << "t,lift\n";
    for (std::size_t i = 0; i < r.lift_history.size(); ++i)
      f << r.lift_history_t[i] << ',' << r.lift_history[i] << '\n';
  }
  return 0;
}
