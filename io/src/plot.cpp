#include "gwflow/io/plot.hpp"

#include <fmt/core.h>

#include <cstdlib>
#include <filesystem>

namespace gwflow {

bool run_plot_script(const std::string& script, const std::vector<std::string>& args, const std::string& what) {
  std::string python = "python3";
  for (const char* p : {"/usr/bin/python3", "/usr/local/bin/python3"})
    if (std::filesystem::exists(p)) {
      python = p;
      break;
    }
  const std::string path = (std::filesystem::path(GWFLOW_TOOLS_DIR) / script).string();
  std::string cmd = fmt::format("\"{}\" \"{}\"", python, path);
  for (const auto& a : args) cmd += fmt::format(" \"{}\"", a);
  cmd += " 2>&1";
  if (std::system(cmd.c_str()) == 0) return true;
  fmt::print(stderr, "warning: could not draw {} (needs python3-matplotlib)\n", what);
  return false;
}

}  // namespace gwflow
