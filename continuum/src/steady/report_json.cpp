#include "gwflow/continuum/steady/report_json.hpp"

#include "gwflow/continuum/case_file.hpp"

#include <cmath>

namespace gwflow {

nlohmann::json steady_report_json(const SteadyProblem& problem, const SteadySummary& s, const SolveReport& rep) {
  nlohmann::json j;
  j["case"] = problem.scene().name;
  j["converged"] = rep.converged;
  j["mean_solid_fraction"] = s.mean_solid_fraction;
  j["surface_solid_velocity_m_s"] = s.surface_solid_velocity;
  j["max_granular_temperature_m2_s2"] = s.max_granular_temperature;
  j["granular_surface_height_m"] = s.granular_surface_height;
  j["half_concentration_height_m"] = s.half_concentration_height;
  j["flowing_layer_thickness_m"] = s.flowing_layer_thickness;
  j["solid_discharge_m2_s"] = s.solid_discharge;
  j["fluid_discharge_m2_s"] = problem.terms().fluid_phase ? nlohmann::json(s.fluid_discharge) : nlohmann::json(nullptr);
  j["bed_normal_stress_Pa"] = s.bed_normal_stress;
  j["top_granular_pressure_Pa"] = s.top_granular_pressure;
  j["restitution_clip_depth_fraction"] = s.restitution_clip_fraction;
  j["jammed"] = s.jammed;
  j["inverted_layers"] = s.inverted_layers;
  if (s.plane_shear) {
    const PlaneShearSummary& p = *s.plane_shear;
    auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    j["plane_shear"] = {{"shear_stress_Pa", p.shear_stress},
                        {"upper_shear_stress_Pa", p.upper_shear_stress},
                        {"normal_stress_Pa", p.normal_stress},
                        {"lower_normal_stress_Pa", p.lower_normal_stress},
                        {"lower_wall_slip_m_s", p.lower_wall_slip},
                        {"upper_wall_slip_m_s", p.upper_wall_slip},
                        {"stress_ratio", p.stress_ratio},
                        {"bulk_cells", p.bulk_cells},
                        {"bulk_solid_fraction", number(p.bulk_solid_fraction)},
                        {"bulk_granular_temperature_m2_s2", number(p.bulk_granular_temperature)},
                        {"bulk_shear_rate_1_s", number(p.bulk_shear_rate)},
                        {"scaled_pressure", number(p.scaled_pressure)},
                        {"scaled_temperature", number(p.scaled_temperature)}};
  }
  j["newton_iterations"] = rep.newton_iterations;
  j["continuation_steps"] = rep.continuation_steps;
  j["warm_start"] = rep.warm_start;
  j["final_residual_norm"] = rep.residual_norm;
  // What "converged" checked: the residual at or below numerics.tolerance, or, above it, a
  // round-off floor (the full Newton step below the state's round-off, or Newton stagnated at the
  // end of a continuation, with the residual below √tolerance) — a frictional plug's stiff rows.
  j["tolerance"] = problem.scene().numerics.tolerance;
  j["converged_to"] = !rep.converged ? nlohmann::json(nullptr)
                      : rep.residual_norm <= problem.scene().numerics.tolerance ? nlohmann::json("tolerance")
                                                                               : nlohmann::json("round-off floor");
  j["wall_time_s"] = rep.wall_seconds;
  j["message"] = rep.message;
  if (rep.transient_column != ColumnMotion::unjudged) j["transient_start_column"] = to_string(rep.transient_column);
  if (!rep.failed_starts.empty()) {
    j["failed_starts"] = nlohmann::json::array();
    for (const auto& f : rep.failed_starts) j["failed_starts"].push_back({{"start", f.start}, {"why", f.why}});
  }
  j["cells"] = problem.grid().cells();
  // The grid the answer lies on: the scene's, or the front-following start's own (profiles.csv's z
  // are its centres).
  j["grid"] = rep.front_following_start ? "front_following" : "scene";
  if (rep.front_following_start) j["regrids"] = rep.regrids;
  nlohmann::json params;
  for (const auto& [k, v] : resolved_parameters(problem.scene())) params[k] = v;
  j["parameters"] = params;
  return j;
}

}  // namespace gwflow
