#pragma once
#include <CLI/CLI.hpp>

namespace gwflow::cli {
// `gwflow calibrate CASE.toml DATA.csv --fit key=lo:hi... [--sigma field=value]... [--fields f,...]
//  [--set key=value]... [--out DIR]`
void add_calibrate_command(CLI::App& app);
}  // namespace gwflow::cli
