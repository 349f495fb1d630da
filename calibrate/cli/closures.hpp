#pragma once
#include <CLI/CLI.hpp>

namespace gwflow::cli {
// `gwflow closures PROFILES.csv --case CASE.toml [--z-min Z] [--out DIR]`: each closure against
// coarse-grained fields, with its own best-fit constant.
void add_closures_command(CLI::App& app);
}  // namespace gwflow::cli
