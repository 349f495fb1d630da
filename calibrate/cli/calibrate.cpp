// Thin front end of the calibration: parse arguments, read the data, fit, write calibrated.toml
// and calibration.json, report.
#include "calibrate.hpp"
#include "../../io/cli/common_options.hpp"

#include <fmt/core.h>
#include <glog/logging.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "gwflow/calibrate/calibration.hpp"
#include "gwflow/io/progress.hpp"
#include "gwflow/continuum/case_file.hpp"
#include "gwflow/io/output_dir.hpp"

namespace gwflow::cli {
namespace fs = std::filesystem;

namespace {
// The closure constants by their paper names, with the bounds a fit gets when none are given.
struct NamedParameter {
  const char *name, *key;
  double lower, upper;
  bool log_scale = false;  // η spans six decades: fitted as ln η
};
const NamedParameter kNamedParameters[] = {
    {"e_d", "grains.restitution_dry", 0.3, 0.99},  {"phi", "grains.friction_angle_deg", 10.0, 45.0},
    {"eta", "friction.coefficient", 1e-6, 1.0, true},    {"gamma1", "friction.exponent_1", 1.01, 5.0},
    {"gamma2", "friction.exponent_2", 1.0, 10.0},  {"alpha_min", "friction.alpha_min", 0.3, 0.6},
    {"alpha_max", "friction.alpha_max", 0.58, 0.74}, {"psi", "wall.specularity", 1e-4, 1.0},
    {"e_w", "wall.restitution", 0.3, 1.0},
};

// A cold solve this close to the fit's (max relative difference) is the same solution: the
// solver's tolerance 1e-10 on the residual leaves ~1e-8 in the profiles.
constexpr double kReproducedDifference = 1e-6;

struct CalibrateArgs {
  std::string case_path, case_option, out_dir;
  std::vector<std::string> params;
  std::vector<std::string> data;  // FILE or FILE@key=value,key=value
  std::vector<std::string> predict;  // held-out runs, the same form
  std::vector<std::string> fits, sigmas, sets, starts;
  std::vector<std::string> fields{"alpha_s", "u_s", "theta"};
  std::string kernel;  // shape:width of the data's coarse-graining kernel
  int max_iterations = 50;
  int start_fits = 1;
  bool verbose = false;
};

int run_calibrate(CalibrateArgs a) {
  // `gwflow calibrate --case CASE DATA…` or `gwflow calibrate CASE DATA…`.
  if (!a.case_option.empty()) {
    if (!a.case_path.empty()) a.data.insert(a.data.begin(), a.case_path);
    a.case_path = a.case_option;
  }
  if (a.case_path.empty() || a.data.empty()) {
    fmt::print(stderr, "error: give a case file and at least one data file\n");
    return 2;
  }
  for (const auto& name : a.params) {
    const NamedParameter* found = nullptr;
    for (const auto& n : kNamedParameters)
      if (name == n.name || name == n.key) found = &n;
    if (!found) {
      std::string names;
      for (const auto& n : kNamedParameters) names += std::string(names.empty() ? "" : ", ") + n.name;
      fmt::print(stderr, "error: --params: unknown parameter '{}' (known: {}; other keys via --fit key=lower:upper)\n", name, names);
      return 2;
    }
    a.fits.push_back(fmt::format("{}={}:{}{}", found->key, found->lower, found->upper, found->log_scale ? ":log" : ""));
  }
  std::string text;
  try {
    text = read_case_text(a.case_path);
  } catch (const CaseError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  std::vector<FitParameter> params;
  std::map<std::string, double> sigma;
  std::vector<std::pair<std::string, std::vector<double>>> start_values;
  std::vector<CalibrationRun> runs, held_out;
  try {
    for (const auto& s : a.fits) {
      const auto eq = s.find('='), colon = s.find(':');
      if (eq == std::string::npos || colon == std::string::npos || colon < eq)
        throw CaseError(fmt::format("--fit '{}': expected key=lower:upper[:log], e.g. grains.restitution_dry=0.5:0.98", s));
      std::string upper = s.substr(colon + 1);
      bool log_scale = false;
      if (const auto c2 = upper.find(':'); c2 != std::string::npos) {
        if (upper.substr(c2 + 1) != "log")
          throw CaseError(fmt::format("--fit '{}': the third field can only be 'log' (fit the logarithm)", s));
        log_scale = true;
        upper = upper.substr(0, c2);
      }
      params.push_back({s.substr(0, eq), std::stod(s.substr(eq + 1, colon - eq - 1)), std::stod(upper), log_scale});
    }
    if (params.empty()) throw CaseError("give the parameters to fit: --params e_d,phi,... or --fit key=lower:upper");
    for (const auto& s : a.starts) {
      const auto eq = s.find('=');
      if (eq == std::string::npos) throw CaseError(fmt::format("--start '{}': expected key=value,value,...", s));
      std::vector<double> values;
      std::stringstream ss(s.substr(eq + 1));
      for (std::string item; std::getline(ss, item, ',');) values.push_back(std::stod(item));
      if (values.empty()) throw CaseError(fmt::format("--start '{}': no values", s));
      start_values.emplace_back(s.substr(0, eq), values);
    }
    for (const auto& s : a.sigmas) {
      const auto eq = s.find('=');
      if (eq == std::string::npos) throw CaseError(fmt::format("--sigma '{}': expected field=value", s));
      sigma[s.substr(0, eq)] = std::stod(s.substr(eq + 1));
    }
    auto read_run = [&](const std::string& d) {
      // FILE@key=v,key=v, or FILE.csv:key=v,key=v
      auto at = d.find('@');
      if (at == std::string::npos)
        for (const char* ext : {".csv:", ".h5:"})
          if (const auto p = d.find(ext); p != std::string::npos) at = p + std::string(ext).size() - 1;
      CalibrationRun run;
      run.label = d;
      const std::string file = d.substr(0, at);
      if (at != std::string::npos) {
        std::stringstream ss(d.substr(at + 1));
        std::string item;
        while (std::getline(ss, item, ',')) run.overrides.push_back(item);
      }
      run.target = {Profiles::read(file), a.fields, sigma, {}};
      if (!a.kernel.empty()) run.target.kernel = cg::parse_kernel_spec(a.kernel);
      auto sets = a.sets;
      sets.insert(sets.end(), run.overrides.begin(), run.overrides.end());
      parse_case(text, a.case_path, sets);  // refuse a bad case before any solve
      return run;
    };
    for (const auto& d : a.data) runs.push_back(read_run(d));
    for (const auto& d : a.predict) held_out.push_back(read_run(d));
  } catch (const CaseError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  CalibrationOptions options;
  options.max_iterations = a.max_iterations;
  options.verbose = a.verbose;
  options.held_out = held_out;
  options.start_values = start_values;
  options.start_fits = a.start_fits;
  const Scene scene = parse_case(text, a.case_path, a.sets);
  const fs::path out = a.out_dir.empty() ? fs::path("out") / (scene.name + "_calibrated") : fs::path(a.out_dir);
  std::optional<OutputDir> folder = prepare_output_dir(out);  // before the fit
  if (!folder) return 2;
  CalibrationResult r;
  try {
    std::optional<StatusLine> status;  // -v prints Ceres' own lines instead
    if (!a.verbose) status.emplace("calibrate");
    r = calibrate(text, a.case_path, a.sets, params, runs, options);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  {
    std::string header = "# calibrated by gwflow calibrate from " + a.case_path + " against";
    for (const auto& d : a.data) header += " " + d;
    write_text(*folder, "calibrated.toml", header + "\n" + r.calibrated_case);
  }
  nlohmann::json j;
  j["converged"] = r.converged;
  j["message"] = r.message;
  j["evaluations"] = r.evaluations;
  j["cold_starts"] = r.cold_starts;
  j["residuals"] = r.residuals;
  j["final_cost"] = r.final_cost;
  if (r.fit_costs.size() > 1) j["fit_costs"] = r.fit_costs;
  if (!r.start_costs.empty()) {
    j["start_costs"] = nlohmann::json::array();
    for (double c : r.start_costs) j["start_costs"].push_back(std::isfinite(c) ? nlohmann::json(c) : nlohmann::json(nullptr));
  }
  j["wall_time_s"] = r.seconds;
  for (size_t k = 0; k < r.keys.size(); ++k)
    j["parameters"][r.keys[k]] = {{"initial", r.initial[k]}, {"value", r.values[k]}, {"standard_error", r.standard_errors[k]}};
  for (size_t i = 0; i < r.keys.size(); ++i)
    for (size_t k = 0; k < r.keys.size(); ++k)
      j["correlation"][r.keys[i]][r.keys[k]] = r.correlation(static_cast<long>(i), static_cast<long>(k));
  for (const auto& [field, rms] : r.rms_normalised_residual) j["rms_residual_in_sigma"][field] = rms;
  std::vector<std::string> warnings;
  for (const auto& [field, n] : r.unusable_points) {
    j["unusable_points"][field] = n;
    warnings.push_back(fmt::format("{}: {} data point{} inside the model's column left out (the value or its standard "
                                   "error is not a finite number, or σ ≤ 0)", field, n, n == 1 ? "" : "s"));
  }
  // The fit's own model profiles, one file per run in the order given (fitted.csv for one run).
  // Where a cold solve lands elsewhere, `gwflow solve calibrated.toml` gives another steady state
  // of the same scene, and these files are what the fit matched.
  for (size_t k = 0; k < runs.size(); ++k) {
    const std::string file = runs.size() == 1 ? "fitted.csv" : fmt::format("fitted_{}.csv", k + 1);
    const bool have = k < r.fitted_profiles.size() && !r.fitted_profiles[k].z.empty();
    if (have) folder->write(file, [&](const std::string& path) { r.fitted_profiles[k].write_csv(path); });
    const double d = k < r.cold_start_difference.size() ? r.cold_start_difference[k] : NAN;
    nlohmann::json run{{"data", runs[k].label}, {"fitted_profiles", have ? file : ""}};
    run["cold_start_difference"] = std::isfinite(d) ? nlohmann::json(d) : nlohmann::json(nullptr);
    j["runs"].push_back(run);
    if (!(d < kReproducedDifference))
      warnings.push_back(std::isfinite(d) ? fmt::format("{}: a cold solve of calibrated.toml finds another steady state "
                                                        "(max relative difference {:.2g} in αs, u_s, Θ); {} holds the fit's",
                                                        runs[k].label, d, file)
                                          : fmt::format("{}: a cold solve of calibrated.toml does not converge; {} holds "
                                                        "the fit's solution", runs[k].label, file));
  }
  // The held-out runs: predicted_<k>.csv, the model at the fitted values with no refit.
  for (size_t k = 0; k < held_out.size(); ++k) {
    const std::string file = fmt::format("predicted_{}.csv", k + 1);
    const bool have = k < r.predicted_profiles.size() && !r.predicted_profiles[k].z.empty();
    if (have) folder->write(file, [&](const std::string& path) { r.predicted_profiles[k].write_csv(path); });
    else warnings.push_back(fmt::format("{}: the calibrated model has no steady solution there", held_out[k].label));
    const double d = k < r.predicted_cold_start_difference.size() ? r.predicted_cold_start_difference[k] : NAN;
    j["predicted"].push_back({{"data", held_out[k].label}, {"predicted_profiles", have ? file : ""},
                              {"cold_start_difference", std::isfinite(d) ? nlohmann::json(d) : nlohmann::json(nullptr)}});
    if (have && !(d < kReproducedDifference))
      warnings.push_back(fmt::format("{}: a cold solve of calibrated.toml there lands elsewhere (max relative difference {:.2g}); "
                                     "{} holds the solution on the fitted branch", held_out[k].label, d, file));
  }
  for (const auto& [field, rms] : r.predicted_rms_normalised_residual) j["predicted_rms_residual_in_sigma"][field] = rms;
  write_text(*folder, "calibration.json", j.dump(2) + "\n");
  folder->commit({"calibrated.toml", "calibration.json", "fitted.csv"});
  for (size_t k = 0; k < r.keys.size(); ++k)
    fmt::print("{:>28} = {:.6g} {}   (from {:.6g})\n", r.keys[k], r.values[k],
               std::isfinite(r.standard_errors[k]) ? fmt::format("± {:.2g}", r.standard_errors[k])
                                                   : std::string("(σ not defined: the data do not constrain it)"),
               r.initial[k]);
  for (const auto& [field, rms] : r.rms_normalised_residual) fmt::print("  RMS residual {:>8}: {:.3f} σ\n", field, rms);
  for (const auto& [field, rms] : r.predicted_rms_normalised_residual)
    fmt::print("  RMS residual {:>8}: {:.3f} σ (predicted, not fitted)\n", field, rms);
  fmt::print("{} steady solves ({} cold), {:.2f} s; {}\n  wrote {}/{{calibrated.toml,calibration.json,fitted*.csv{}}}\n",
             r.evaluations, r.cold_starts, r.seconds, r.converged ? "converged" : "NOT converged: " + r.message, out.string(),
             held_out.empty() ? "" : ",predicted*.csv");
  for (const auto& w : warnings) fmt::print("  warning: {}\n", w);
  return r.converged ? 0 : 1;
}
}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto a = std::make_shared<CalibrateArgs>();
  auto* cmd = app.add_subcommand("calibrate", "fit case parameters to a profiles file (Ceres, solver in the loop)");
  add_quiet(cmd);
  cmd->add_option("case", a->case_path, "case file (TOML): the model and the starting values (or --case)");
  cmd->add_option("data", a->data,
                  "profiles.csv to fit (with <field>_se columns, or give --sigma); several runs as "
                  "FILE@key=value,key=value or FILE.csv:key=value (e.g. run7.csv:scene.slope_deg=7.5)");
  cmd->add_option("--case", a->case_option, "case file, when given as an option");
  cmd->add_option("--predict", a->predict,
                  "a held-out run, as the data are given (repeatable): not fitted, predicted at the fitted values "
                  "(predicted_<k>.csv, and its RMS in calibration.json)")
      ->allow_extra_args(false);  // one token each: the data files may follow
  cmd->add_option("--params", a->params, "closure constants by name with default bounds: e_d, phi, eta, gamma1, gamma2, "
                                         "alpha_min, alpha_max, psi, e_w")
      ->delimiter(',')
      ->allow_extra_args(false);  // one token (comma-separated): the data files follow
  cmd->add_option("--kernel", a->kernel,
                  "the data's coarse-graining kernel, shape:width [m] (e.g. gauss:0.002, as gwflow cg's summary.json "
                  "gives it): the model is compared as that kernel sees it");
  cmd->add_option("--fit", a->fits, "a numeric case key and its bounds: key=lower:upper, or key=lower:upper:log to fit its logarithm (repeatable)");
  cmd->add_option("--start", a->starts,
                  "starting values to try for a fitted key, key=v1,v2,... (repeatable): every combination is "
                  "evaluated once and the fit starts from the lowest cost")
      ->allow_extra_args(false);
  cmd->add_option("--start-fits", a->start_fits, "fit from this many of the lowest-cost starts, keeping the lowest final cost (default 1)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--sigma", a->sigmas, "standard error of a field without an _se column: field=value (repeatable)");
  cmd->add_option("--fields", a->fields, "fields that enter the fit (default alpha_s,u_s,theta)")->delimiter(',')->allow_extra_args(false);
  cmd->add_option("--set", a->sets, "override a case key: dotted.key=value (repeatable)");
  cmd->add_option("--out", a->out_dir, "output folder (default out/<case>_calibrated/)");
  cmd->add_option("--max-iterations", a->max_iterations, "Levenberg–Marquardt iterations (default 50)");
  cmd->add_flag("--verbose,-v", a->verbose, "print the optimiser's progress and Ceres' own warnings (on stderr)");
  cmd->callback([a]() {
    if (a->verbose) FLAGS_minloglevel = google::GLOG_INFO;  // Ceres' log, kept off the console otherwise
    throw CLI::RuntimeError(run_calibrate(*a));  // a copy: run_calibrate resolves --case and --params
  });  // a copy: run_calibrate resolves --case and --params
}

}  // namespace gwflow::cli
