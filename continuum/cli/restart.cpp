#include "restart.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <stdexcept>

#include "gwflow/continuum/case_file.hpp"

namespace gwflow::cli {
namespace fs = std::filesystem;

std::string restart_parameters(const Scene& scene) {
  nlohmann::json j;
  for (const auto& [k, v] : resolved_parameters(scene))
    if (k != "transient.until" && k != "domain.linear_solver" && k != "domain.step_controller")
      j[k] = v;  // how far, and by which solver and step control, may change
  j["domain.model"] = scene.domain.plane2d ? "plane2d" : "column";
  if (scene.domain.plane2d) {
    j["domain.cells_x"] = scene.domain.cells_x;
    j["domain.length"] = scene.domain.length;
  }
  j["transient.changes"] = scene.transient.changes;
  return j.dump();
}

void write_restart(const fs::path& folder, const FieldSeries& series, const std::vector<double>& state,
                   const std::vector<std::vector<double>>& history, const std::string& parameters) {
  FieldSeries restart = series;
  restart.extra.push_back({"state", {state.size()}, state});
  FieldSeries::Array rows{"history", {history.size(), history.empty() ? 0 : history.front().size()}, {}};
  for (const auto& r : history) rows.values.insert(rows.values.end(), r.begin(), r.end());
  restart.extra.push_back(std::move(rows));
  restart.attributes.push_back({"parameters", parameters});
  const fs::path partial = folder / "restart.h5.partial";
  write_field_series_h5(partial.string(), restart);
  fs::rename(partial, folder / "restart.h5");
}

Restart read_restart(const fs::path& folder, size_t state_size, size_t history_columns, const std::string& parameters,
                     double until) {
  const fs::path path = folder / "restart.h5";
  if (!fs::exists(path)) throw std::runtime_error("no restart file, " + path.string() + ": nothing to resume");
  Restart r;
  r.series = read_field_series_h5(path.string(), {"state", "history"}, {"parameters"});
  const std::string written = r.series.attributes.front().second;
  if (written != parameters) {
    const nlohmann::json a = nlohmann::json::parse(written), b = nlohmann::json::parse(parameters);
    std::string keys;
    for (const auto& [k, v] : b.items())
      if (!a.contains(k) || a[k] != v) keys += (keys.empty() ? "" : ", ") + k;
    throw std::runtime_error(fmt::format("{} was written by a run with other parameters ({}); only the end time and the linear solver may change",
                                         path.string(), keys.empty() ? "the set of keys" : keys));
  }
  const FieldSeries::Array* state = r.series.find("state");
  const FieldSeries::Array* history = r.series.find("history");
  if (state->values.size() != state_size || r.series.times.empty() || history->shape.size() != 2 ||
      history->shape[1] != history_columns || history->shape[0] != r.series.times.size())
    throw std::runtime_error(path.string() + " is a restart of another problem (its unknowns or its outputs differ)");
  r.state = state->values;
  for (size_t k = 0; k < history->shape[0]; ++k)
    r.history.emplace_back(history->values.begin() + k * history_columns, history->values.begin() + (k + 1) * history_columns);
  r.time = r.series.times.back();
  r.series.extra.clear();
  r.series.attributes.clear();
  if (!(until > r.time))
    throw std::runtime_error(fmt::format("the restart is at t = {:.6g} s, at or past the end {:.6g} s: give a later --until",
                                         r.time, until));
  return r;
}

}  // namespace gwflow::cli
