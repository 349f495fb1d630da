#pragma once
#include <CLI/CLI.hpp>

namespace gwflow::cli {
// `gwflow dem CASE.toml [--np N] [--out DIR] [--set key=value]...`: a LIGGGHTS periodic chute.
void add_dem_command(CLI::App& app);
}  // namespace gwflow::cli
