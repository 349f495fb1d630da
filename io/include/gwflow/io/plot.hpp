#pragma once
// Figures are drawn by the repository's matplotlib scripts with Debian's python3 (whose
// python3-matplotlib setup.sh installs): one way to call them for every front end.
#include <string>
#include <vector>

namespace gwflow {

// Run `python3 tools/<script> args...` (the repository's tools/ folder); false (after a warning
// naming `what`) if it fails.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args, const std::string& what);

}  // namespace gwflow
