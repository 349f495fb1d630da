#pragma once
#include <CLI/CLI.hpp>

namespace gwflow::cli {
// `gwflow run CASE.toml [--until T] [--out DIR] [--cells N] [--set key=value]... [--from-steady]`
void add_run_command(CLI::App& app);
// `gwflow stability CASE.toml [--out DIR] [--cells N] [--set key=value]... [--modes K]`
void add_stability_command(CLI::App& app);
}  // namespace gwflow::cli
