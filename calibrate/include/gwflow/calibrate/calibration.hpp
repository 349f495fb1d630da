#pragma once
// Calibration of case parameters against measured (e.g. coarse-grained DEM) profiles: bounded
// nonlinear least squares (Ceres, Levenberg–Marquardt) with residuals weighted by the data's
// standard errors, the steady solver inside the loop, warm-started between evaluations.
#include <Eigen/Dense>

#include <map>
#include <string>
#include <vector>

#include "gwflow/io/profiles.hpp"

namespace gwflow {

struct FitParameter {
  std::string key;       // a numeric case key, e.g. "grains.restitution_dry"
  double lower, upper;   // bounds
};

struct CalibrationTarget {
  Profiles data;                        // depths and fields to fit; "<field>_se" columns are used
  std::vector<std::string> fields;      // which fields enter the fit
  std::map<std::string, double> sigma;  // a field's standard error where the data has no _se column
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
  std::vector<std::pair<std::string, double>> rms_normalised_residual;  // per field, in units of σ
  int evaluations = 0;  // steady solves
  int residuals = 0;
  double final_cost = 0.0;  // ½ Σ r²
  double seconds = 0.0;
  std::string message;
  std::string calibrated_case;  // the case as TOML with the fitted values
};

// The case (its text, plus fixed overrides) is solved at each trial parameter vector.
CalibrationResult calibrate(const std::string& case_text, const std::string& case_name,
                            const std::vector<std::string>& fixed_overrides, const std::vector<FitParameter>& parameters,
                            const CalibrationTarget& target, const CalibrationOptions& options = {});

}  // namespace gwflow
