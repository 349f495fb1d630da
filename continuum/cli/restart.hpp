#pragma once
// The restart file of `gwflow run` (the column and the (x, z) box): restart.h5 in the output
// folder, rewritten whole at every output time and renamed over the last — the state, the series
// of fields and the history so far, and the run's parameters — so that a run stopped or killed at
// any moment leaves a complete one, and `--resume` goes on from it.
#include <filesystem>
#include <string>
#include <vector>

#include "gwflow/continuum/model/scene.hpp"
#include "gwflow/io/field_series.hpp"

namespace gwflow::cli {

// The parameters a restart must share with the case that resumes it: every resolved one but the
// end time, which a resumed run may move on.
std::string restart_parameters(const Scene& scene);

struct Restart {
  FieldSeries series;                        // the fields so far (no extras)
  std::vector<double> state;                 // the unknowns at the last output time
  std::vector<std::vector<double>> history;  // one row per output time
  double time = 0.0;                         // the last output time [s]
};

// Writes `folder`/restart.h5 (through restart.h5.partial).
void write_restart(const std::filesystem::path& folder, const FieldSeries& series, const std::vector<double>& state,
                   const std::vector<std::vector<double>>& history, const std::string& parameters);

// Reads `folder`/restart.h5 for a run of `parameters` with `state_size` unknowns and history rows
// of `history_columns`, to go on to `until`. Throws std::runtime_error saying what is wrong: no
// file, another problem's, other parameters (the keys named), a restart at or past `until`.
Restart read_restart(const std::filesystem::path& folder, size_t state_size, size_t history_columns,
                     const std::string& parameters, double until);

}  // namespace gwflow::cli
