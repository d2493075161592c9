#include "snapshot.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "common/h5.hpp"

namespace thinfsi::fluid_app {

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw std::runtime_error(tmp + ": cannot write (is the folder writable?)");
    out << text;
    out.flush();
    if (!out) throw std::runtime_error(tmp + ": write failed (disk full?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error(tmp + ": cannot rename to " + path);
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
      if (f.rfind("rod:", 0) == 0)  // the snapshot holds the rod, with this many points
        e.rod_points = std::stoul(f.substr(4));
      else
        e.fields.push_back(f);
    }
    entries_.push_back(e);
  }
}

std::string SnapshotSeries::write(const thinfsi::fluid::Solver& solver,
                                  const std::vector<Extra>& extra, int index,
                                  const std::vector<double>& rod) {
  if (index >= 0 && std::size_t(index) < entries_.size()) entries_.resize(std::size_t(index));
  const thinfsi::fluid::Grid& g = solver.grid();
  const std::size_t n = std::size_t(g.nx) * std::size_t(g.ny);
  std::vector<double> rho(n), u(n), v(n), p(n), mach(n);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t k = std::size_t(j) * std::size_t(g.nx) + std::size_t(i);
      const thinfsi::fluid::Primitive w = solver.primitive(i, j);
      rho[k] = w.rho, u[k] = w.u, v[k] = w.v, p[k] = w.p;
      mach[k] = std::sqrt(w.u * w.u + w.v * w.v) / solver.gas().sound_speed(w.rho, w.p);
    }
  std::ostringstream name;
  name << "fields_" << std::setw(6) << std::setfill('0') << entries_.size() << ".h5";
  const std::string path = directory_ + "/" + name.str();
  thinfsi::common::H5Writer h5(path);
  std::vector<double> xn(std::size_t(g.nx) + 1), yn(std::size_t(g.ny) + 1);
  for (int i = 0; i <= g.nx; ++i)
    xn[std::size_t(i)] = g.x0 + i * g.dx;
  for (int j = 0; j <= g.ny; ++j)
    yn[std::size_t(j)] = g.y0 + j * g.dy;
  h5.write("grid/x", xn, {xn.size()});
  h5.write("grid/y", yn, {yn.size()});
  const std::vector<std::size_t> dims{std::size_t(g.ny), std::size_t(g.nx)};
  Entry e{name.str(), solver.time(), {"rho", "u", "v", "p", "mach"}};
  h5.write("fields/rho", rho, dims);
  h5.write("fields/u", u, dims);
  h5.write("fields/v", v, dims);
  h5.write("fields/p", p, dims);
  h5.write("fields/mach", mach, dims);
  for (const Extra& x : extra) {
    h5.write("fields/" + x.name, x.values, dims);
    e.fields.push_back(x.name);
  }
  if (rod.size() >= 4) {
    e.rod_points = rod.size() / 2;
    h5.write("rod/points", rod, {e.rod_points, 2});
    std::vector<long long> line(e.rod_points);
    for (std::size_t k = 0; k < line.size(); ++k)
      line[k] = static_cast<long long>(k);
    h5.write_int("rod/connectivity", line, {1, e.rod_points});
  }
  h5.write_attr("/", "time", solver.time());
  h5.write_attr("/", "step", double(solver.steps()));
  h5.write_attr("/", "gamma", solver.gas().gamma);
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
    if (e.rod_points) list << " rod:" << e.rod_points;
    list << '\n';
  }
  write_file_atomic(directory_ + "/fields.series", list.str());
  std::ostringstream x;
  x << std::setprecision(17);
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"fluid\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Entry& e : entries_) {
    if (e.rod_points)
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
    if (e.rod_points) {
      x << "   <Grid Name=\"rod\" GridType=\"Uniform\">\n"
        << "    <Topology TopologyType=\"Polyline\" NumberOfElements=\"1\" NodesPerElement=\""
        << e.rod_points << "\">\n     <DataItem Dimensions=\"1 " << e.rod_points
        << "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << e.file
        << ":/rod/connectivity</DataItem>\n    </Topology>\n"
        << "    <Geometry GeometryType=\"XY\">\n     <DataItem Dimensions=\"" << e.rod_points
        << " 2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << e.file
        << ":/rod/points</DataItem>\n    </Geometry>\n   </Grid>\n   </Grid>\n";
    }
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  write_file_atomic(directory_ + "/fields.xmf", x.str());
}

}  // namespace thinfsi::fluid_app