// Synthetic round trip: profiles solved at known parameters, plus Gaussian noise of known σ, are
// fitted from other starting values; the fit must recover the known values within 3 of its own
// reported standard errors, and the normalised residual must be ~1 (the noise level).
#include <gtest/gtest.h>

#include <random>

#include "gwflow/calibrate/calibration.hpp"
#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/steady1d.hpp"
#include "gwflow/continuum/steady_profiles.hpp"

using namespace gwflow;

TEST(Calibration, SyntheticRoundTripRecoversRestitutionAndFrictionAngle) {
  const std::string text = read_case_text(std::string(GWFLOW_CASES_DIR) + "/erodible_bed.toml");
  const std::vector<std::string> fixed{"numerics.cells=100"};
  // Truth: Table 1 (e_d = 0.9, φ = 20°).
  const Scene truth = parse_case(text, "erodible_bed.toml", fixed);
  SteadyProblem problem(truth, Grid::make(truth.depth, 100, truth.numerics.grid, truth.numerics.bed_refinement));
  Vector x;
  ASSERT_TRUE(solve_steady(problem, x).converged);
  Profiles data = steady_profiles(problem, x);
  const std::map<std::string, double> sigma{{"alpha_s", 0.005}, {"u_s", 0.005}, {"theta", 1e-4}};
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (auto& [name, values] : data.columns)
    if (sigma.count(name))
      for (double& v : values) v += sigma.at(name) * noise(rng);
  CalibrationTarget target{data, {"alpha_s", "u_s", "theta"}, sigma};
  const std::vector<FitParameter> params{{"grains.restitution_dry", 0.5, 0.98}, {"grains.friction_angle_deg", 15.0, 30.0}};
  const std::string start_text = case_text_with(text, "erodible_bed.toml",
                                                {"grains.restitution_dry=0.85", "grains.friction_angle_deg=22"});
  const CalibrationResult r = calibrate(start_text, "erodible_bed.toml", fixed, params, target);
  std::printf("fit: e_d = %.5f ± %.5f, φ = %.4f ± %.4f (correlation %.3f), %d solves, %.2f s; %s\n", r.values[0],
              r.standard_errors[0], r.values[1], r.standard_errors[1], r.correlation(0, 1), r.evaluations, r.seconds,
              r.message.c_str());
  for (const auto& [field, rms] : r.rms_normalised_residual) std::printf("  %s: RMS residual %.3f σ\n", field.c_str(), rms);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LT(std::abs(r.values[0] - 0.9), 3 * r.standard_errors[0]);
  EXPECT_LT(std::abs(r.values[1] - 20.0), 3 * r.standard_errors[1]);
  EXPECT_LT(r.standard_errors[0], 0.05);  // the data do constrain them
  EXPECT_LT(r.standard_errors[1], 2.0);
  for (const auto& [field, rms] : r.rms_normalised_residual) {
    EXPECT_GT(rms, 0.7) << field;
    EXPECT_LT(rms, 1.3) << field;
  }
  // The calibrated case loads as is and carries the fitted values.
  const Scene fitted = parse_case(r.calibrated_case, "fitted.toml");
  EXPECT_NEAR(fitted.grains.restitution_dry, r.values[0], 1e-12);
}
