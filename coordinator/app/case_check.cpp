#include "case_check.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <utility>
#include <vector>

#include "case_setup.hpp"
#include "common/case_checks.hpp"
#include "common/case_file.hpp"
#include "coupled_case.pb.h"
#include "rod_case.hpp"
#include "structures.hpp"

namespace thinfsi::coordinator {
namespace {

namespace fs = std::filesystem;
using thinfsi::common::CaseError;

// The rod's interface as the coordinator and the fluid hold it (messages, the polyline, the
// quadrature); measured 1.5 kB per node for both together.
constexpr long kInterfaceBytesPerNode = 2000;

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Problems of one case, one line each ("\n  key: problem").
class Problems {
 public:
  explicit Problems(std::string origin) : origin_(std::move(origin)) {}
  void require(bool ok, const std::string& key, const std::string& problem) {
    if (!ok) text_ += "\n  " + key + ": " + problem;
  }
  // Runs one part's own check and keeps its problems, without the origin it repeats.
  template <class F>
  void part(F&& check) {
    try {
      check();
    } catch (const CaseError& e) {
      std::string m = e.what();
      for (const std::string& head : {origin_ + ": invalid case:", origin_ + ":"}) {
        if (m.rfind(head, 0) == 0) {
          m = m.substr(head.size());
          break;
        }
      }
      if (m.rfind("\n", 0) != 0) m = "\n  " + m.substr(m.find_first_not_of(' '));
      text_ += m;
    }
  }
  bool any() const { return !text_.empty(); }
  void finish() const {
    if (any()) throw CaseError(origin_ + ": invalid case:" + text_);
  }

 private:
  std::string origin_, text_;
};

void check_own_keys(Problems& p, const thinfsi::CoupledCase& c) {
  for (char ch : c.name())
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.')) {
      p.require(false, "name",
                "'" + c.name() +
                    "': use letters, digits, '_', '-', '.' only (it names the output folder)");
      break;
    }
  p.require(c.end_time() >= 0, "end_time", num(c.end_time()) + ": must be >= 0 (s)");
  p.require(c.max_steps() >= 0, "max_steps",
            std::to_string(c.max_steps()) + ": must be >= 0 (0: no limit)");
  p.require(c.end_time() > 0 || c.max_steps() > 0, "end_time",
            "the coupled phase needs an end: set end_time (or max_steps)");
  const auto& h = c.hold();
  p.require(h.max_time() >= 0, "hold.max_time", num(h.max_time()) + ": must be >= 0 (s)");
  p.require(h.max_steps() >= 0, "hold.max_steps", std::to_string(h.max_steps()) + ": must be >= 0");
  p.require(h.tolerance() >= 0, "hold.tolerance", num(h.tolerance()) + ": must be >= 0");
  if (h.enabled())
    p.require(h.max_time() > 0 || h.max_steps() > 0 || h.tolerance() > 0, "hold",
              "the held phase needs an end: max_time, max_steps or tolerance");
  const auto& o = c.output();
  p.require(o.interval() >= 0, "output.interval",
            num(o.interval()) + ": must be >= 0 (s; 0: first and last only)");
  p.require(o.checkpoint_interval() >= 0, "output.checkpoint_interval",
            num(o.checkpoint_interval()) + ": must be >= 0 (s; 0: at the end only)");
}

// The rigid and Python structures take only the geometry and the thickness. `key`: the
// structure's key prefix ("structure." or "structures[k].").
void check_geometry(Problems& p, const thinfsi::CoupledCase::Structure& st,
                    const std::string& key) {
  const auto& g = st.geometry();
  if (g.has_straight()) {
    const auto& s = g.straight();
    p.require(s.start().x() != s.end().x() || s.start().y() != s.end().y(),
              key + "geometry.straight.end", "must differ from " + key + "geometry.straight.start");
  } else if (g.has_polyline()) {
    p.require(g.polyline().points_size() >= 2, key + "geometry.polyline.points",
              std::to_string(g.polyline().points_size()) + " points: give at least 2");
  } else {
    p.require(false, key + "geometry", "missing; give straight { ... } or polyline { ... }");
  }
  p.require(st.section().thickness() >= 0, key + "section.thickness",
            num(st.section().thickness()) + ": must be >= 0 (m)");
}

// The rigid structure's motion block: only for solver "rigid"; a free one needs its mass.
void check_rigid(Problems& p, const thinfsi::CoupledCase::Structure& st, const std::string& solver,
                 const std::string& key) {
  if (!st.has_rigid()) return;
  const auto& r = st.rigid();
  p.require(solver == "rigid", key + "rigid",
            "is for solver \"rigid\"; this structure's solver is \"" + solver +
                "\": remove the block or set " + key + "solver: \"rigid\"");
  p.require(r.motion().empty() || r.motion() == "held" || r.motion() == "free",
            key + "rigid.motion", "\"" + r.motion() + "\" is not one of: held, free");
  if (r.motion() != "free") return;
  p.require(r.mass_per_length() > 0 && std::isfinite(r.mass_per_length()),
            key + "rigid.mass_per_length",
            num(r.mass_per_length()) + ": a free rigid structure needs its mass, > 0 (kg/m^2)");
}

// The structure starts inside the fluid's domain: the ghost fluid method only sees what lies on
// the grid.
void check_inside(Problems& p, const thinfsi::CoupledCase& c,
                  const thinfsi::CoupledCase::Structure& st, const std::string& key) {
  const auto& g = c.grid();
  const double x0 = g.origin().x(), y0 = g.origin().y(), x1 = x0 + g.lx(), y1 = y0 + g.ly();
  std::vector<std::pair<std::string, const thinfsi::RodCase::Point*>> points;
  const auto& geo = st.geometry();
  if (geo.has_straight()) {
    points.push_back({key + "geometry.straight.start", &geo.straight().start()});
    points.push_back({key + "geometry.straight.end", &geo.straight().end()});
  }
  for (int k = 0; k < geo.polyline().points_size(); ++k)
    points.push_back(
        {key + "geometry.polyline.points[" + std::to_string(k) + "]", &geo.polyline().points(k)});
  for (const auto& [name, pt] : points) {
    if (pt->x() >= x0 && pt->x() <= x1 && pt->y() >= y0 && pt->y() <= y1) continue;
    std::ostringstream m;
    m << '(' << pt->x() << ", " << pt->y() << ") lies outside the fluid's domain [" << x0 << ", "
      << x1 << "] x [" << y0 << ", " << y1
      << "]; move the structure or enlarge the grid (grid.origin, grid.lx, grid.ly)";
    p.require(false, name, m.str());
  }
}

// Several structures: each named once, with letters, digits and '_' (the names head history.csv
// columns and output files).
void check_names(Problems& p, const thinfsi::CoupledCase& c) {
  std::vector<std::string> seen;
  for (int k = 0; k < c.structures_size(); ++k) {
    const std::string name = thinfsi::rod_app::structure_name(c.structures(k), k);
    const std::string key = "structures[" + std::to_string(k) + "].name";
    bool ok = true;
    for (char ch : name)
      ok = ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_');
    p.require(ok, key, "'" + name + "': use letters, digits and '_' only");
    for (std::size_t m = 0; m < seen.size(); ++m)
      p.require(
          seen[m] != name, key,
          "'" + name + "' names structures[" + std::to_string(m) + "] too; give each its own");
    seen.push_back(name);
  }
}

long rod_nodes(const thinfsi::CoupledCase::Structure& st) {
  const auto& g = st.geometry();
  return g.has_straight() ? g.straight().n_elements() + 1L : long(g.polyline().points_size());
}

std::string solver_of(const thinfsi::CoupledCase::Structure& st) {
  return st.solver().empty() ? "rod" : st.solver();
}

// The coupling block: the scheme's name, and the implicit scheme's options in their ranges.
void check_coupling(Problems& p, const thinfsi::CoupledCase& c) {
  const std::string scheme = c.coupling().scheme();
  if (!scheme.empty() && scheme != "explicit" && scheme != "implicit") {
    p.require(false, "coupling.scheme", "\"" + scheme + "\": use \"explicit\" or \"implicit\"");
    return;
  }
  if (const std::optional<ImplicitOptions> o = implicit_options(c)) {
    for (const std::string& line : implicit_option_problems(*o)) {
      const std::size_t colon = line.find(" = ");
      p.require(false, line.substr(0, colon), line.substr(colon + 3));
    }
  } else if (c.has_coupling() &&
             (!c.coupling().acceleration().empty() || c.coupling().relaxation() != 0 ||
              c.coupling().tolerance() != 0 || c.coupling().max_iterations() != 0 ||
              c.coupling().reuse_steps() != 0)) {
    p.require(false, "coupling.scheme",
              "the explicit scheme takes no acceleration, relaxation, tolerance, max_iterations "
              "or reuse_steps: set scheme: \"implicit\" or remove them");
  }
}

}  // namespace

std::optional<ImplicitOptions> implicit_options(const thinfsi::CoupledCase& c) {
  const auto& k = c.coupling();
  if (k.scheme() != "implicit") return std::nullopt;
  ImplicitOptions o;
  if (!k.acceleration().empty()) o.acceleration = k.acceleration();
  if (k.relaxation() != 0) o.relaxation = k.relaxation();
  if (k.tolerance() != 0) o.tolerance = k.tolerance();
  if (k.max_iterations() != 0) o.max_iterations = k.max_iterations();
  o.reuse_steps = k.reuse_steps();
  return o;
}

void check_coupled_case(const thinfsi::CoupledCase& c, const std::string& origin,
                        std::optional<double> available_memory, bool fluid_here) {
  // First every number finite: the range checks would misread nan and inf.
  thinfsi::common::require_finite(c, origin);
  if (!available_memory) available_memory = thinfsi::common::available_memory_bytes();

  Problems p(origin);
  check_own_keys(p, c);
  int count = 0;  // stays 0 when the case gives both `structure` and `structures`
  p.part([&] { count = thinfsi::rod_app::structure_count(c, origin); });
  if (count == 0) p.finish();
  check_names(p, c);
  std::vector<thinfsi::CoupledCase::Structure> structures;
  for (int k = 0; k < count; ++k)
    structures.push_back(c.structures_size() ? c.structures(k) : c.structure());
  check_coupling(p, c);
  if (count > 1 && c.coupling().scheme() == "implicit")
    p.require(false, "coupling.scheme",
              "\"implicit\" runs one structure; this case lists " + std::to_string(count) +
                  ": use scheme: \"explicit\" for several structures");

  // The memory of fluid and rods together, before the parts' checks build anything (the rod's
  // builds a probe rod).
  if (c.grid().nx() >= 1 && c.grid().ny() >= 1) {
    std::vector<thinfsi::common::MemoryPart> parts;
    if (fluid_here) parts.push_back(thinfsi::fluid_app::fluid_memory(c.grid().nx(), c.grid().ny()));
    for (const auto& st : structures) {
      const long nodes = rod_nodes(st);
      if (solver_of(st) != "rod" || nodes < 2) continue;
      parts.push_back(thinfsi::rod_app::rod_memory(nodes));
      parts.push_back({"the interface's copies in the coordinator and the fluid: " +
                           std::to_string(kInterfaceBytesPerNode) + " bytes per node x " +
                           std::to_string(nodes) + " nodes",
                       double(kInterfaceBytesPerNode) * double(nodes)});
    }
    bool fits = true;
    p.part([&] {
      fits = false;
      thinfsi::common::require_memory(parts, available_memory, origin);
      fits = true;
    });
    if (!fits) p.finish();
  }

  p.part([&] { thinfsi::fluid_app::fluid_setup_from(c, origin, fluid_here); });
  for (int k = 0; k < count; ++k) {
    const auto& st = structures[std::size_t(k)];
    const std::string key = thinfsi::rod_app::structure_key(c, k);
    const std::string solver = solver_of(st);
    if (c.grid().lx() > 0 && c.grid().ly() > 0) check_inside(p, c, st, key);
    if (solver == "rod")
      p.part([&] {
        thinfsi::rod_app::rod_params_of(thinfsi::rod_app::with_structure(c, k, origin), origin,
                                        key);
      });
    else if (solver == "rigid" || solver == "python")
      check_geometry(p, st, key);
    else
      p.require(false, key + "solver", "'" + solver + "' is not one of: rod, rigid, python");
    check_rigid(p, st, solver, key);
  }
  p.finish();
}

std::string output_folder_problem(const std::string& out) {
  std::error_code ec;
  fs::path dir = out;
  while (!dir.empty() && !fs::exists(dir, ec))
    dir = dir.parent_path();
  if (dir.empty()) dir = ".";
  if (!fs::is_directory(dir, ec))
    return "--out " + out + ": " + dir.string() +
           " is a file, not a folder; choose an output folder elsewhere";
  // Only a file actually created tells (permissions, a read-only file system, root or not).
  std::string probe = (dir / ".thinfsi-write-test.XXXXXX").string();
  const int fd = mkstemp(probe.data());
  if (fd < 0) {
    const std::string why = std::strerror(errno);
    return "--out " + out + ": cannot write in " + dir.string() + " (" + why +
           "); choose another output folder or make this one writable";
  }
  close(fd);
  unlink(probe.c_str());
  return "";
}

}  // namespace thinfsi::coordinator
