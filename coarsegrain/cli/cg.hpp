#pragma once
#include <CLI/CLI.hpp>

namespace gwflow::cli {
// `gwflow cg RUN_DIR [...]` (a `gwflow dem` run: geometry from run.json) or
// `gwflow cg --particles GLOB [--contacts GLOB] [--density RHO] [...]` (plain LIGGGHTS dumps).
void add_cg_command(CLI::App& app);
}  // namespace gwflow::cli
