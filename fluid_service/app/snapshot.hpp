// Snapshots of the fluid fields in HDF5, and the XDMF file that makes them a time series for
// ParaView and VisIt. The layout is in docs/output.md.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "fluid/solver.hpp"

namespace thinfsi::fluid_app {

class SnapshotSeries {
 public:
  // Writes into `directory` (created if missing): fields_NNNNNN.h5 and fields.xmf. The list of
  // snapshots is kept in fields.series beside them, so a resumed run continues the series.
  explicit SnapshotSeries(std::string directory);

  // Writes the current state of `solver` as the next snapshot and rewrites fields.xmf.
  // `extra` fields (name, cell values nx*ny, row-major with x fastest) are written beside the
  // standard ones (rho, u, v, p, mach): `values`, or when `make` is given, what it returns, asked
  // for when that field is written (so that a whole-grid field is held only while it is written).
  struct Extra {
    std::string name;
    std::vector<double> values;
    std::function<std::vector<double>()> make = {};
  };
  // `index` < 0: the next one. A given index replaces that snapshot and drops any later ones
  // (after a restart they belong to the abandoned part of the run).
  // `rod`: a polyline (x0, y0, x1, y1, ...) drawn with the fluid in the XDMF (the structure as
  // the fluid sees it); empty: none.
  std::string write(const thinfsi::fluid::Solver& solver, const std::vector<Extra>& extra = {},
                    int index = -1, const std::vector<double>& rod = {});
  // The same with several rods: rod 0 in /rod, rod k > 0 in /rod_<k> of the snapshot, each a
  // polyline block of the XDMF ("rod", "rod_<k>"); a rod with fewer than two points is left out.
  std::string write_rods(const thinfsi::fluid::Solver& solver, const std::vector<Extra>& extra,
                         int index, const std::vector<std::vector<double>>& rods);
  // The same snapshot with its five fields from field(q): field q of every interior cell,
  // row-major (nx * ny numbers), q = 0..4 for rho, u, v, p, mach (field_value), each asked for
  // once and in that order while the file is built (a process that gathers them from others
  // holds one at a time).
  using FieldSource = std::function<std::vector<double>(int q)>;
  std::string write_rods(const thinfsi::fluid::Grid& grid, const thinfsi::fluid::Gas& gas,
                         double time, long steps, const FieldSource& field,
                         const std::vector<Extra>& extra, int index,
                         const std::vector<std::vector<double>>& rods);
  static constexpr int kFields = 5;
  // Field q (0..4: rho, u, v, p, mach) of a cell from its primitives.
  static double field_value(const thinfsi::fluid::Primitive& w, const thinfsi::fluid::Gas& gas,
                            int q);
  // The group of rod k in a snapshot: "rod" for the first, "rod_<k>" for the others.
  static std::string rod_group(std::size_t k);

  int count() const { return int(entries_.size()); }

 private:
  struct Entry {
    std::string file;
    double time;
    std::vector<std::string> fields;
    std::vector<std::size_t> rod_points;  // per rod group (rod, rod_1, ...): its points, 0 none
  };
  void write_index(const thinfsi::fluid::Grid& grid) const;
  std::string directory_;
  std::vector<Entry> entries_;
};

// Writes `text` to `path` atomically (temp file + rename).
void write_file_atomic(const std::string& path, const std::string& text);

}  // namespace thinfsi::fluid_app