#include "case_input.hpp"

#include <fmt/core.h>

#include <exception>

namespace gwflow::cli {

std::optional<CaseDocument> read_case_or_refuse(const std::string& path, std::vector<std::string> sets,
                                                std::optional<int> cells) {
  if (cells) sets.push_back(fmt::format("numerics.cells={}", *cells));
  try {
    return CaseDocument::read(path, sets);
  } catch (const std::exception& e) {  // CaseError, and a file toml++ cannot read
    fmt::print(stderr, "error: {}\n", e.what());
    return std::nullopt;
  }
}

}  // namespace gwflow::cli
