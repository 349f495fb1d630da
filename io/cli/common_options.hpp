#pragma once
// The options every subcommand spells the same way (docs/user-guide.md, "Commands").
#include <CLI/CLI.hpp>

#include <string>

namespace gwflow::cli {

// --no-plot: the run writes its data and draws no figure. A plain flag (CLI11's "!--no-plot"
// negation shows as `--no-plot{false}` in --help, which reads as if it took a value).
inline CLI::Option* add_no_plot(CLI::App* cmd, bool& plot, const std::string& figure) {
  return cmd->add_flag_callback("--no-plot", [&plot] { plot = false; }, "do not draw " + figure);
}

}  // namespace gwflow::cli
