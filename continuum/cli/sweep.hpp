#pragma once
#include <CLI/CLI.hpp>

namespace gwflow::cli {
// `gwflow sweep SPEC.toml [--out DIR] [--samples N]`, also as `mpirun -np N gwflow sweep …`.
void add_sweep_command(CLI::App& app);
}  // namespace gwflow::cli
