#pragma once
#include <CLI/CLI.hpp>

namespace gwflow::cli {
// `gwflow compare A.csv B.csv [--out DIR] [--fields f,...]`: any two profile files (solver or
// coarse-grained) on their common depth range.
void add_compare_command(CLI::App& app);
}  // namespace gwflow::cli
