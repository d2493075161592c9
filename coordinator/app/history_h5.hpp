// history.h5: the per-step history of a coupled run (history.csv) as HDF5 datasets, one per
// column, for h5py, ParaView and the plot script (docs/output.md).
#pragma once

#include <string>

namespace thinfsi::coordinator {

// Converts `csv` (the run loop's history.csv) into `h5` (written atomically). Text columns
// become integer codes with the names in an attribute: phase (0 held, 1 coupled) and limiter.
void write_history_h5(const std::string& csv, const std::string& h5);

}  // namespace thinfsi::coordinator
