// plate_run: Mach 1.8 flow past a fixed thin plate (docs/method.md 4.1) with the ghost fluid
// method, run to a steady state; writes the profiles and the face pressures as CSV.
//
//   plate_run --alpha 18 --nx 170 --ny 100 --flux roe --tol 1e-3 --out runs/plate_18_170
//   (also --thickness CELLS, --max-time T, --threads N, --cfl C)
//
// Files in --out: summary.csv (one row), profile_<name>.csv (x, p, p_exact, covered),
// faces.csv (s, p_windward, p_leeward, exact values), history.csv (t, lift).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "ghost/plate.hpp"

namespace {

[[noreturn]] void usage(const std::string& what) {
  std::cerr << "plate_run: " << what
            << "\nusage: plate_run [--alpha DEG] [--nx N] [--ny N] [--flux efm|godunov|roe|hllc]"
               " [--tol T] [--thickness CELLS] [--max-time T] [--threads N] [--cfl C] [--start "
               "exact|uniform] [--extra-below ROWS] [--shift-y CELLS]"
               " [--out DIR]\n";
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  ghost::PlateSetup s;
  std::string out;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (k + 1 >= argc) usage("option " + a + " needs a value");
    const std::string v = argv[++k];
    try {
      if (a == "--alpha")
        s.alpha_deg = std::stod(v);
      else if (a == "--nx")
        s.nx = std::stoi(v);
      else if (a == "--ny")
        s.ny = std::stoi(v);
      else if (a == "--flux")
        s.flux = fluid::parse_flux_kind(v);
      else if (a == "--tol")
        s.tol = std::stod(v);
      else if (a == "--thickness")
        s.thickness_cells = std::stod(v);
      else if (a == "--max-time")
        s.max_time = std::stod(v);
      else if (a == "--threads")
        s.threads = std::stoi(v);
      else if (a == "--cfl")
        s.cfl = std::stod(v);
      else if (a == "--out")
        out = v;
      else if (a == "--extra-below")
        s.extra_below = std::stoi(v);
      else if (a == "--shift-y")
        s.shift_y = std::stod(v);
      else if (a == "--start")
        s.exact_start = (v == "exact");
      else
        usage("unknown option " + a);
    } catch (const std::exception& e) {
      usage("bad value '" + v + "' for " + a + ": " + e.what());
    }
  }
  const ghost::PlateResult r = ghost::run_plate(s);
  std::printf(
      "alpha %.1f grid %dx%d flux %s: lift %.5f (exact %.5f, error %.3f %%), p_w %.4f (exact "
      "%.4f), p_l %.4f (exact %.4f), t %.3f, %ld steps, rate %.2e (%s, tol %.1e), %.1f s\n",
      s.alpha_deg, s.nx, s.ny, std::string(fluid::flux_name(s.flux)).c_str(), r.lift, r.lift_exact,
      r.lift_error_pct, r.p_windward, r.exact.p_windward, r.p_leeward, r.exact.p_leeward, r.time,
      r.steps, r.rate, r.steady ? "steady" : "max_time", s.tol, r.wall_seconds);
  if (out.empty()) return 0;
  std::filesystem::create_directories(out);
  {
    std::ofstream f(out + "/summary.csv");
    f << "alpha,nx,ny,flux,thickness_cells,lift,lift_exact,lift_error_pct,p_windward,"
         "p_windward_exact,p_leeward,p_leeward_exact,time,steps,rate,tol,steady,wall_s,band_s\n";
    f.precision(10);
    f << s.alpha_deg << ',' << s.nx << ',' << s.ny << ',' << fluid::flux_name(s.flux) << ','
      << s.thickness_cells << ',' << r.lift << ',' << r.lift_exact << ',' << r.lift_error_pct << ','
      << r.p_windward << ',' << r.exact.p_windward << ',' << r.p_leeward << ',' << r.exact.p_leeward
      << ',' << r.time << ',' << r.steps << ',' << r.rate << ',' << s.tol << ','
      << (r.steady ? 1 : 0) << ',' << r.wall_seconds << ',' << r.band_seconds << '\n';
  }
  for (const ghost::Profile& p : r.profiles) {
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
