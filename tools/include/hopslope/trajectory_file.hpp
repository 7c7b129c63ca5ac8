#pragma once
// A run's trajectory as a file of a result folder: CSV (trajectory_csv, report.hpp) or
// HDF5 (--trajectory-format hdf5). The HDF5 file holds one 1-D dataset per CSV column,
// named exactly like the column, with the same values (float64; `stance` int8), each with
// a `unit` attribute, and file attributes with the provenance the run's JSON carries
// (docs/schema/README.md, "Trajectories in HDF5"). It is built in memory (HDF5's core driver, no
// file on disk) and handed to ResultFolder::write as bytes, so that it is staged and
// published whole with the rest of the folder.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hopslope/runner.hpp"

namespace hopslope {

// One column of a trajectory file: its name (the CSV's header), its unit ("1" for the
// stance flag) and its values, one per sample.
struct TrajectoryColumn {
  const char* name;
  const char* unit;
  bool integer;  // stance: 0/1
  std::vector<double> values;
};
// The trajectory's columns, in the CSV's order, with the CSV's values (bit for bit: the
// CSV writes each double in its shortest round-trip text).
std::vector<TrajectoryColumn> trajectory_columns(const RunResult& r);

// Whether this build can write HDF5 (configured with HOPSLOPE_HDF5 and libhdf5 found).
bool hdf5_available();

// The HDF5 file of `r`'s trajectory, as bytes. `attributes` become string attributes of
// the file's root group, `command` a 1-D string attribute "command" (the command line).
// Throws OutputError if HDF5 fails, or if this build has none.
std::string trajectory_hdf5(const RunResult& r, const std::vector<std::pair<std::string, std::string>>& attributes,
                            const std::vector<std::string>& command);

}  // namespace hopslope
