#pragma once
// Calibration of case parameters against measured (e.g. coarse-grained DEM) profiles: bounded
// nonlinear least squares (Ceres, Levenberg–Marquardt) with residuals weighted by the data's
// standard errors, the steady solver inside the loop, warm-started between evaluations.
#include <Eigen/Dense>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gwflow/coarsegrain/kernel_view.hpp"
#include "gwflow/io/profiles.hpp"

namespace gwflow {

struct FitParameter {
  std::string key;       // a numeric case key, e.g. "grains.restitution_dry"
  double lower, upper;   // bounds
  // Fitted as its logarithm (bounds > 0): for a constant known only to its order of magnitude,
  // such as Eq. 19's η (1e-5 … 0.1), whose cost is far from quadratic in η itself. The standard
  // error reported is of the value (σ_value = value · σ_ln).
  bool log_scale = false;
};

struct CalibrationTarget {
  Profiles data;                        // depths and fields to fit; "<field>_se" columns are used
  std::vector<std::string> fields;      // which fields enter the fit
  std::map<std::string, double> sigma;  // a field's standard error where the data has no _se column
  // The kernel that coarse-grained the data: the model is then compared as that kernel sees it
  // (cg::as_coarse_grained); none compares the model's point values.
  std::optional<cg::KernelSpec> kernel;
};

// One measured run: its data and what sets it apart from the case (e.g. its slope).
struct CalibrationRun {
  std::string label;
  std::vector<std::string> overrides;
  CalibrationTarget target;
};

struct CalibrationOptions {
  int max_iterations = 50;
  bool verbose = false;
};

struct CalibrationResult {
  bool converged = false;
  std::vector<std::string> keys;
  std::vector<double> initial, values, standard_errors;  // σ from the covariance (JᵀJ)⁻¹
  Eigen::MatrixXd correlation;
  std::vector<std::pair<std::string, double>> rms_normalised_residual;  // per run and field ("run:field"; the field
                                                                        // alone for one run), in units of σ
  int evaluations = 0;  // steady solves
  int cold_starts = 0;  // of them, solves whose warm start failed (the cold path ran)
  int residuals = 0;
  double final_cost = 0.0;  // ½ Σ r²
  double seconds = 0.0;
  std::string message;
  std::string calibrated_case;  // the case as TOML with the fitted values
  // Per run: the model's profiles at the fitted values, as the fit solved them and compared them
  // (seen through the run's kernel where it has one; empty if that solve failed), and the max relative difference (αs, u_s, Θ) of a cold solve of the same scene
  // from them — 0 to the tolerance where `gwflow solve calibrated.toml` reproduces the fit, large
  // where the scene has another steady state that the cold path finds; NaN where it fails.
  std::vector<Profiles> fitted_profiles;
  std::vector<double> cold_start_difference;
};

// The case (its text, plus fixed overrides, plus each run's overrides) is solved for every run at
// each trial parameter vector; all runs' residuals enter one least-squares problem.
CalibrationResult calibrate(const std::string& case_text, const std::string& case_name,
                            const std::vector<std::string>& fixed_overrides, const std::vector<FitParameter>& parameters,
                            const std::vector<CalibrationRun>& runs, const CalibrationOptions& options = {});

// One run: the case as it is.
CalibrationResult calibrate(const std::string& case_text, const std::string& case_name,
                            const std::vector<std::string>& fixed_overrides, const std::vector<FitParameter>& parameters,
                            const CalibrationTarget& target, const CalibrationOptions& options = {});

}  // namespace gwflow
