#pragma once
// The prologue every subcommand that runs a continuum case shares: the case file read and parsed
// once, with its --set overrides and --cells, where given, as numerics.cells (validated as that key
// is: --cells 0 is refused, not taken for "the case's"). A refused case is said on stderr as
// "error: …" and gives nullopt; the subcommand then exits 2, with nothing written.
#include <optional>
#include <string>
#include <vector>

#include "gwflow/continuum/case_file.hpp"

namespace gwflow::cli {

std::optional<CaseDocument> read_case_or_refuse(const std::string& path, std::vector<std::string> sets,
                                                std::optional<int> cells = std::nullopt);

}  // namespace gwflow::cli
