#pragma once
#include <CLI/CLI.hpp>

namespace gwflow::cli {
// `gwflow solve CASE.toml [--out DIR] [--cells N] [--set key=value]... [--continue key=a:b]`
void add_solve_command(CLI::App& app);
}  // namespace gwflow::cli
