// The output folder of a coupled run. A run writes into an empty folder, or into its own: a
// folder marked by the file .thinfsi-run that holds no results yet (the launcher prepares it and
// puts the services' logs there), or the folder of the run it resumes. A folder holding anything
// else is refused, so that two runs' snapshots never mix. --overwrite removes the files a run
// writes (the names listed in docs/output.md) and nothing else; a user's own files stay. A
// launch.log (the launcher's output sent into the folder by its caller) is neither counted nor
// removed.
#pragma once

#include <string>
#include <vector>

namespace thinfsi::coordinator {

enum class FolderUse { fresh, resume, overwrite };

// Whether `name` (a file directly in the output folder, or "plots/NAME") is one a run writes.
bool is_run_file(const std::string& name);

// Makes `dir` ready for a run: creates it, refuses (std::invalid_argument, saying what is there
// and what to do) a folder that is not the run's own, removes the run files for `overwrite`,
// writes the marker. Returns the names removed.
std::vector<std::string> prepare_output_dir(const std::string& dir, FolderUse use);

}  // namespace thinfsi::coordinator
