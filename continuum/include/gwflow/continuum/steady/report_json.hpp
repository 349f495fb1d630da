#pragma once
// A steady solve as JSON: the summary's results in the paper's terms, with units in the keys, the
// solve's own report, the grid and the resolved parameters. One writer for summary.json
// (gwflow solve) and the Python module's result, so that both say the same thing by the same names
// (docs/user-guide.md, "Outputs").
#include <nlohmann/json.hpp>

#include "gwflow/continuum/steady/diagnostics.hpp"
#include "gwflow/continuum/steady/solve.hpp"

namespace gwflow {

nlohmann::json steady_report_json(const SteadyProblem& problem, const SteadySummary& summary, const SolveReport& report);

}  // namespace gwflow
