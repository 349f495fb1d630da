#pragma once
#include <CLI/CLI.hpp>

namespace gwflow::cli {
// `gwflow foam CASE.toml [--out DIR] [--cells N] [--until T] [--chunk T] [--time-step DT]
//  [--set key=value]... [--write-only]`: the OpenFOAM twin of a case, run to a steady state.
void add_foam_command(CLI::App& app);
}  // namespace gwflow::cli
