#include "snapshot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "common/file_write.hpp"
#include "common/h5.hpp"

namespace thinfsi::fluid_app {

void write_file_atomic(const std::string& path, const std::string& text) {
  thinfsi::common::replace_file(path, text);  // never through a link at either name
}

SnapshotSeries::SnapshotSeries(std::string directory) : directory_(std::move(directory)) {
  std::filesystem::create_directories(directory_);
  std::ifstream in(directory_ + "/fields.series");  // "file time field ... [rod:N]" per line
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    Entry e;
    std::string time;
    if (!(words >> e.file >> time)) continue;
    e.time = std::stod(time);
    for (std::string f; words >> f;) {
      // "rod:N" (the first rod, N points), "rod_<k>:N" (rod k): the snapshot holds that rod
      const std::size_t colon = f.find(':');
      if (f.rfind("rod", 0) == 0 && colon != std::string::npos) {
        const std::string group = f.substr(0, colon);
        const std::size_t k = group == "rod" ? 0 : std::stoul(group.substr(4));
        if (e.rod_points.size() <= k) e.rod_points.resize(k + 1, 0);
        e.rod_points[k] = std::stoul(f.substr(colon + 1));
      } else {
        e.fields.push_back(f);
      }
    }
    entries_.push_back(e);
  }
}

std::string SnapshotSeries::rod_group(std::size_t k) {
  return k == 0 ? "rod" : "rod_" + std::to_string(k);
}

std::string SnapshotSeries::write(const thinfsi::fluid::Solver& solver,
                                  const std::vector<Extra>& extra, int index,
                                  const std::vector<double>& rod) {
  return write_rods(solver, extra, index, {rod});
}

double SnapshotSeries::field_value(const thinfsi::fluid::Primitive& w,
                                   const thinfsi::fluid::Gas& gas, int q) {
  switch (q) {
    case 0:
      return w.rho;
    case 1:
      return w.u;
    case 2:
      return w.v;
    case 3:
      return w.p;
    default:
      return std::sqrt(w.u * w.u + w.v * w.v) / gas.sound_speed(w.rho, w.p);
  }
}

std::string SnapshotSeries::write_rods(const thinfsi::fluid::Solver& solver,
                                       const std::vector<Extra>& extra, int index,
                                       const std::vector<std::vector<double>>& rods) {
  const thinfsi::fluid::Grid& g = solver.grid();
  auto field = [&](int q) {
    std::vector<double> f(std::size_t(g.nx) * std::size_t(g.ny));
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        f[std::size_t(j) * std::size_t(g.nx) + std::size_t(i)] =
            field_value(solver.primitive(i, j), solver.gas(), q);
    return f;
  };
  return write_rods(g, solver.gas(), solver.time(), solver.steps(), field, extra, index, rods);
}

std::string SnapshotSeries::write_rods(const thinfsi::fluid::Grid& g,
                                       const thinfsi::fluid::Gas& gas, double time, long steps,
                                       const FieldSource& field, const std::vector<Extra>& extra,
                                       int index, const std::vector<std::vector<double>>& rods) {
  if (index >= 0 && std::size_t(index) < entries_.size()) entries_.resize(std::size_t(index));
  std::ostringstream name;
  name << "fields_" << std::setw(6) << std::setfill('0') << entries_.size() << ".h5";
  const std::string path = directory_ + "/" + name.str();
  // The file's size is known: its space is reserved on disk and each field written as it is made.
  const std::size_t cells = std::size_t(g.nx) * std::size_t(g.ny);
  std::size_t bytes = 8 * ((kFields + extra.size()) * cells + std::size_t(g.nx + g.ny + 2));
  for (const std::vector<double>& rod : rods)
    bytes += 8 * rod.size() + 4 * rod.size();  // the points and their connectivity
  thinfsi::common::H5Writer h5(path, bytes);
  std::vector<double> xn(std::size_t(g.nx) + 1), yn(std::size_t(g.ny) + 1);
  for (int i = 0; i <= g.nx; ++i)
    xn[std::size_t(i)] = g.x0 + i * g.dx;
  for (int j = 0; j <= g.ny; ++j)
    yn[std::size_t(j)] = g.y0 + j * g.dy;
  h5.write("grid/x", xn, {xn.size()});
  h5.write("grid/y", yn, {yn.size()});
  const std::vector<std::size_t> dims{std::size_t(g.ny), std::size_t(g.nx)};
  Entry e{name.str(), time, {"rho", "u", "v", "p", "mach"}};
  for (int q = 0; q < kFields; ++q)
    h5.write("fields/" + e.fields[std::size_t(q)], field(q), dims);
  for (const Extra& x : extra) {
    h5.write("fields/" + x.name, x.make ? x.make() : x.values, dims);
    e.fields.push_back(x.name);
  }
  for (std::size_t r = 0; r < rods.size(); ++r) {
    const std::vector<double>& rod = rods[r];
    if (rod.size() < 4) continue;
    e.rod_points.resize(rods.size(), 0);
    const std::size_t points = rod.size() / 2;
    e.rod_points[r] = points;
    h5.write(rod_group(r) + "/points", rod, {points, 2});
    std::vector<long long> line(points);
    for (std::size_t k = 0; k < line.size(); ++k)
      line[k] = static_cast<long long>(k);
    h5.write_int(rod_group(r) + "/connectivity", line, {1, points});
  }
  h5.write_attr("/", "time", time);
  h5.write_attr("/", "step", double(steps));
  h5.write_attr("/", "gamma", gas.gamma);
  h5.commit();
  entries_.push_back(e);
  write_index(g);
  return path;
}

void SnapshotSeries::write_index(const thinfsi::fluid::Grid& g) const {
  std::ostringstream list;
  list << std::setprecision(17);
  for (const Entry& e : entries_) {
    list << e.file << ' ' << e.time;
    for (const std::string& f : e.fields)
      list << ' ' << f;
    for (std::size_t r = 0; r < e.rod_points.size(); ++r)
      if (e.rod_points[r]) list << ' ' << rod_group(r) << ':' << e.rod_points[r];
    list << '\n';
  }
  write_file_atomic(directory_ + "/fields.series", list.str());
  std::ostringstream x;
  x << std::setprecision(17);
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"fluid\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Entry& e : entries_) {
    const bool any_rod =
        std::any_of(e.rod_points.begin(), e.rod_points.end(), [](std::size_t n) { return n > 0; });
    if (any_rod)
      x << "   <Grid Name=\"step\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
        << "    <Time Value=\"" << e.time << "\"/>\n";
    x << "   <Grid Name=\"fluid\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << e.time << "\"/>\n"
      << "    <Topology TopologyType=\"2DRectMesh\" Dimensions=\"" << g.ny + 1 << " " << g.nx + 1
      << "\"/>\n"
      << "    <Geometry GeometryType=\"VXVY\">\n"
      << "     <DataItem Dimensions=\"" << g.nx + 1 << "\" NumberType=\"Float\" Precision=\"8\" "
      << "Format=\"HDF\">" << e.file << ":/grid/x</DataItem>\n"
      << "     <DataItem Dimensions=\"" << g.ny + 1 << "\" NumberType=\"Float\" Precision=\"8\" "
      << "Format=\"HDF\">" << e.file << ":/grid/y</DataItem>\n"
      << "    </Geometry>\n";
    for (const std::string& f : e.fields)
      x << "    <Attribute Name=\"" << f << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        << "     <DataItem Dimensions=\"" << g.ny << " " << g.nx
        << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << e.file << ":/fields/" << f
        << "</DataItem>\n    </Attribute>\n";
    x << "   </Grid>\n";
    for (std::size_t r = 0; r < e.rod_points.size(); ++r) {
      const std::size_t n = e.rod_points[r];
      if (n == 0) continue;
      const std::string group = rod_group(r);
      x << "   <Grid Name=\"" << group << "\" GridType=\"Uniform\">\n"
        << "    <Topology TopologyType=\"Polyline\" NumberOfElements=\"1\" NodesPerElement=\"" << n
        << "\">\n     <DataItem Dimensions=\"1 " << n
        << "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << e.file << ":/" << group
        << "/connectivity</DataItem>\n    </Topology>\n"
        << "    <Geometry GeometryType=\"XY\">\n     <DataItem Dimensions=\"" << n
        << " 2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << e.file << ":/" << group
        << "/points</DataItem>\n    </Geometry>\n   </Grid>\n";
    }
    if (any_rod) x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  write_file_atomic(directory_ + "/fields.xmf", x.str());
}

}  // namespace thinfsi::fluid_app