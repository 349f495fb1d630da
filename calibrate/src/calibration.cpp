#include "gwflow/calibrate/calibration.hpp"

#include <ceres/ceres.h>
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>

#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/steady/solve.hpp"
#include "gwflow/continuum/steady/profiles.hpp"
#include "gwflow/io/heartbeat.hpp"

namespace gwflow {
namespace {

// The data points that enter the fit: one residual each, (model − data)/σ.
struct DataPoint {
  size_t field;  // index into target.fields
  double z, value, sigma;
};

// Only depths inside the model's column enter: the centres of the case's grid, the range
// `gwflow compare` uses. Outside it a profile has no model value; extrapolating the end cells flat
// put the model's top cell against the DEM's dilute tail (αs ~ 1e-7 ± 1e-7: one point at 3e6 σ
// decided the whole fit) and its bed cell against the rough base's bumps below z = 0.
// Points inside the column whose value or standard error is not a finite number (σ ≤ 0 too) are
// left out and counted in `unusable`, per field, so that the caller can say so.
std::vector<DataPoint> data_points(const CalibrationTarget& t, double z_lo, double z_hi,
                                   std::map<std::string, int>* unusable = nullptr) {
  std::vector<DataPoint> pts;
  for (size_t f = 0; f < t.fields.size(); ++f) {
    const std::string& name = t.fields[f];
    if (!t.data.has(name)) throw std::invalid_argument("the data have no column " + name);
    const auto& v = t.data.get(name);
    const bool has_se = t.data.has(name + "_se");
    const auto it = t.sigma.find(name);
    if (!has_se && it == t.sigma.end())
      throw std::invalid_argument("no standard error for " + name + ": give a " + name + "_se column or a sigma");
    for (size_t i = 0; i < t.data.z.size(); ++i) {
      const double s = has_se ? t.data.get(name + "_se")[i] : it->second;
      const double z = t.data.z[i];
      if (!(z >= z_lo && z <= z_hi)) continue;
      if (std::isfinite(v[i]) && std::isfinite(s) && s > 0) pts.push_back({f, z, v[i], s});
      else if (unusable) ++(*unusable)[name];
    }
  }
  return pts;
}

// The fit's coordinate of a parameter value, and back (the logarithm for log_scale).
double internal_of(const FitParameter& f, double value) { return f.log_scale ? std::log(value) : value; }
double value_of(const FitParameter& f, double internal) { return f.log_scale ? std::exp(internal) : internal; }

// One steady solve per run and evaluation, each warm-started from the stored solution nearest in
// parameter space.
class ModelResiduals {
 public:
  ModelResiduals(std::string text, std::string name, std::vector<std::string> fixed, std::vector<FitParameter> params,
                 const std::vector<CalibrationRun>& runs)
      : text_(std::move(text)), name_(std::move(name)), fixed_(std::move(fixed)), params_(std::move(params)),
        runs_(runs), points_(runs.size()), solved_(runs.size()), views_(runs.size()) {
    for (size_t r = 0; r < runs.size(); ++r) {
      const Scene scene = scene_of(r, overrides(nullptr));
      const Grid grid = Grid::make(scene.depth, scene.numerics.cells, scene.numerics.grid, scene.numerics.bed_refinement);
      std::map<std::string, int> unusable;
      points_[r] = data_points(runs[r].target, grid.centres.front(), grid.centres.back(), &unusable);
      for (const auto& [field, n] : unusable) unusable_.emplace_back(runs[r].label.empty() ? field : runs[r].label + ":" + field, n);
      if (points_[r].empty())
        throw CaseError("calibrate: no data point of " + (runs[r].label.empty() ? std::string("the data") : runs[r].label) +
                        fmt::format(" lies inside the model's column (z from {:.4g} to {:.4g} m)", grid.centres.front(),
                                    grid.centres.back()));
    }
  }

  int residual_count() const {
    int n = 0;
    for (const auto& p : points_) n += static_cast<int>(p.size());
    return n;
  }
  int evaluations() const { return evaluations_; }
  const std::vector<std::pair<std::string, int>>& unusable_points() const { return unusable_; }
  int cold_starts() const { return cold_starts_; }

  // The fixed overrides plus the parameters at p, in the fit's own coordinates (none when p is
  // null: the case's own values).
  std::vector<std::string> overrides(const double* p) const {
    auto o = fixed_;
    if (p)
      for (size_t k = 0; k < params_.size(); ++k)
        o.push_back(fmt::format("{}={:.17g}", params_[k].key, value_of(params_[k], p[k])));
    return o;
  }

  // The model as run r's data see it: through its coarse-graining kernel, if it has one (its
  // weights kept while the grid stays: a fitted depth would change it).
  Profiles seen(size_t run, Profiles model) const {
    const auto& k = runs_[run].target.kernel;
    if (!k) return model;
    auto& view = views_[run];
    if (!view || view->z() != model.z) view.emplace(model.z, *k);
    return view->apply(model);
  }

  Scene scene_of(size_t run, std::vector<std::string> o) const {
    o.insert(o.end(), runs_[run].overrides.begin(), runs_[run].overrides.end());
    return parse_case(text_, name_, o);
  }

  // Run r's scene at p, solved from the stored solution nearest to p (cold if none fits); not
  // converged where the parameters make no valid case.
  struct RunSolve {
    std::unique_ptr<SteadyProblem> problem;
    Vector x;
    bool converged = false, warm = false;
  };
  RunSolve solve_run(size_t r, const double* p) const {
    RunSolve out;
    Scene scene;
    try {
      scene = scene_of(r, overrides(p));
    } catch (const CaseError&) {
      return out;
    }
    out.problem = std::make_unique<SteadyProblem>(
        scene, Grid::make(scene.depth, scene.numerics.cells, scene.numerics.grid, scene.numerics.bed_refinement));
    SolveOptions so;
    if (const Vector* start = nearest_solution(r, p); start && start->size() == out.problem->size()) so.initial = *start;
    const SolveReport rep = solve_steady(*out.problem, out.x, so);
    out.converged = rep.converged;
    out.warm = rep.warm_start;
    return out;
  }

  bool operator()(double const* const* parameters, double* residuals) const {
    double* out = residuals;
    for (size_t r = 0; r < runs_.size(); ++r) {
      ++evaluations_;
      const RunSolve solved = solve_run(r, parameters[0]);
      if (!solved.warm) ++cold_starts_;
      if (!solved.converged) return false;
      remember(r, parameters[0], solved.x);
      const Profiles model = seen(r, steady_profiles(*solved.problem, solved.x));
      for (const DataPoint& d : points_[r]) {
        const auto& v = model.get(runs_[r].target.fields[d.field]);
        const auto& z = model.z;
        double m;
        if (d.z <= z.front()) m = v.front();
        else if (d.z >= z.back()) m = v.back();
        else {
          const size_t j = static_cast<size_t>(std::upper_bound(z.begin(), z.end(), d.z) - z.begin());
          const double t = (d.z - z[j - 1]) / (z[j] - z[j - 1]);
          m = (1 - t) * v[j - 1] + t * v[j];
        }
        *out++ = (m - d.value) / d.sigma;
      }
    }
    return true;
  }

  // Each run's profiles at p from the fit's own (warm-started) solve, and how far a cold solve of
  // the same scene — what `gwflow solve calibrated.toml` does — lands from them (max |a − b| over
  // max |b| of αs, u_s, Θ; NaN where the cold path fails): a steady scene can have more than one
  // solution, and the cold path need not find the fit's.
  std::vector<Profiles> fitted_profiles(const double* p, std::vector<double>& cold_difference) const {
    std::vector<Profiles> out;
    cold_difference.clear();
    for (size_t r = 0; r < runs_.size(); ++r) {
      const RunSolve solved = solve_run(r, p);
      if (!solved.converged) {
        out.emplace_back();
        cold_difference.push_back(NAN);
        continue;
      }
      out.push_back(seen(r, steady_profiles(*solved.problem, solved.x)));
      Vector cold;
      if (!solve_steady(*solved.problem, cold).converged) {
        cold_difference.push_back(NAN);
        continue;
      }
      cold_difference.push_back(relative_difference(seen(r, steady_profiles(*solved.problem, cold)), out.back(),
                                                    {"alpha_s", "u_s", "theta"}, true)
                                    .worst);
    }
    return out;
  }

  // Run r's solution at p (empty where it does not converge), warm from the stored ones.
  Vector solution_at(size_t r, const double* p) const {
    const RunSolve solved = solve_run(r, p);
    return solved.converged ? solved.x : Vector();
  }
  // A start for run r at p from elsewhere (a fitted run's solution, for a held-out run).
  void seed(size_t r, const double* p, const Vector& x) const {
    if (x.size() > 0) remember(r, p, x);
  }
  size_t runs() const { return runs_.size(); }

  std::vector<std::pair<std::string, double>> rms_per_field(const double* p, bool label_runs = false) const {
    std::vector<double> res(static_cast<size_t>(residual_count()));
    const double* blocks[] = {p};
    std::vector<std::pair<std::string, double>> out;
    if (!(*this)(blocks, res.data())) return out;
    size_t offset = 0;
    for (size_t r = 0; r < runs_.size(); ++r) {
      const auto& fields = runs_[r].target.fields;
      for (size_t f = 0; f < fields.size(); ++f) {
        double s = 0;
        int n = 0;
        for (size_t k = 0; k < points_[r].size(); ++k)
          if (points_[r][k].field == f) {
            s += res[offset + k] * res[offset + k];
            ++n;
          }
        if (n) out.emplace_back(runs_.size() == 1 && !label_runs ? fields[f] : runs_[r].label + ":" + fields[f], std::sqrt(s / n));
      }
      offset += points_[r].size();
    }
    return out;
  }

 private:
  std::string text_, name_;
  std::vector<std::string> fixed_;
  std::vector<FitParameter> params_;
  const std::vector<CalibrationRun>& runs_;
  std::vector<std::vector<DataPoint>> points_;
  std::vector<std::pair<std::string, int>> unusable_;  // per run and field: points left out (NaN value or σ)
  // Warm starts come from the solution nearest in parameter space (each parameter over its bound
  // range), not the last one: after a rejected trust-region step far away, the last solution is
  // that step's, and the next Jacobian, back at the accepted point, would start cold (the slow
  // iterations of a fit to the dry DEM series).
  struct Solved {
    std::vector<double> p;
    Vector x;
  };
  static constexpr size_t kRemembered = 16;
  const Vector* nearest_solution(size_t run, const double* p) const {
    const Vector* best = nullptr;
    double best_d = INFINITY;
    for (const Solved& s : solved_[run]) {
      double d = 0;
      for (size_t k = 0; k < params_.size(); ++k) {
        const double t = (p[k] - s.p[k]) / (internal_of(params_[k], params_[k].upper) - internal_of(params_[k], params_[k].lower));
        d += t * t;
      }
      if (d < best_d) {
        best_d = d;
        best = &s.x;
      }
    }
    return best;
  }
  void remember(size_t run, const double* p, const Vector& x) const {
    auto& list = solved_[run];
    if (list.size() == kRemembered) list.erase(list.begin());
    list.push_back({std::vector<double>(p, p + params_.size()), x});
  }
  // Ceres calls the functor as const; the warm starts and the counts are bookkeeping, not state of
  // the model.
  mutable std::vector<std::vector<Solved>> solved_;
  mutable std::vector<std::optional<cg::KernelView>> views_;
  mutable int evaluations_ = 0, cold_starts_ = 0;
};

// How far apart two scenes are: the sum over their numeric case values of |a − b| / (|a| + |b|).
double scene_distance(const Scene& a, const Scene& b) {
  const auto pa = resolved_parameters(a), pb = resolved_parameters(b);
  double d = 0.0;
  for (size_t k = 0; k < pa.size() && k < pb.size(); ++k) {
    char* end_a = nullptr;
    char* end_b = nullptr;
    const double x = std::strtod(pa[k].second.c_str(), &end_a), y = std::strtod(pb[k].second.c_str(), &end_b);
    if (pa[k].second.empty() || *end_a || pb[k].second.empty() || *end_b || !std::isfinite(x) || !std::isfinite(y)) continue;
    if (x != y) d += std::abs(x - y) / (std::abs(x) + std::abs(y));
  }
  return d;
}

}  // namespace

CalibrationResult calibrate(const std::string& case_text, const std::string& case_name,
                            const std::vector<std::string>& fixed_overrides, const std::vector<FitParameter>& parameters,
                            const CalibrationTarget& target, const CalibrationOptions& options) {
  return calibrate(case_text, case_name, fixed_overrides, parameters, std::vector<CalibrationRun>{{"", {}, target}},
                   options);
}

CalibrationResult calibrate(const std::string& case_text, const std::string& case_name,
                            const std::vector<std::string>& fixed_overrides, const std::vector<FitParameter>& parameters,
                            const std::vector<CalibrationRun>& runs, const CalibrationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CalibrationResult result;
  const Scene base = parse_case(case_text, case_name, fixed_overrides);
  const auto resolved = resolved_parameters(base);
  std::vector<double> p;
  for (const auto& fp : parameters) {
    result.keys.push_back(fp.key);
    const auto it = std::find_if(resolved.begin(), resolved.end(), [&](const auto& kv) { return kv.first == fp.key; });
    if (it == resolved.end()) throw CaseError("calibrate: '" + fp.key + "' is not a case key");
    double v;
    try {
      v = std::stod(it->second);
    } catch (const std::exception&) {
      throw CaseError("calibrate: '" + fp.key + "' is not a number");
    }
    if (!(fp.lower < fp.upper) || v < fp.lower || v > fp.upper)
      throw CaseError(fmt::format("calibrate: '{}' = {} must lie within its bounds [{}, {}]", fp.key, v, fp.lower, fp.upper));
    if (fp.log_scale && !(fp.lower > 0))
      throw CaseError(fmt::format("calibrate: '{}' on a log scale needs a lower bound > 0 (got {})", fp.key, fp.lower));
    result.initial.push_back(v);
    p.push_back(internal_of(fp, v));
  }
  if (runs.empty()) throw CaseError("calibrate: no data to fit");
  ModelResiduals m(case_text, case_name, fixed_overrides, parameters, runs);
  // The starts the fit runs from, lowest cost first: the case's values alone, or the best of the
  // grid of options.start_values.
  std::vector<std::vector<double>> fit_starts{p};
  if (!options.start_values.empty()) {
    // Every combination of the listed starting values, the other parameters at the case's.
    std::vector<std::vector<double>> starts{result.initial};
    for (const auto& [key, values] : options.start_values) {
      const std::string& name = key;  // a structured binding is not captured by a lambda before clang 16
      const auto it = std::find_if(parameters.begin(), parameters.end(), [&](const FitParameter& f) { return f.key == name; });
      if (it == parameters.end()) throw CaseError("calibrate: a start is given for '" + key + "', which is not fitted");
      const size_t k = static_cast<size_t>(it - parameters.begin());
      for (double v : values)  // refused before any solve
        if (!(v >= parameters[k].lower && v <= parameters[k].upper))
          throw CaseError(fmt::format("calibrate: the start {} = {} lies outside its bounds [{}, {}]", key, v, parameters[k].lower,
                                      parameters[k].upper));
      std::vector<std::vector<double>> more;
      for (const auto& s : starts)
        for (double v : values) {
          auto t = s;
          t[k] = v;
          more.push_back(t);
        }
      starts = std::move(more);
    }
    std::vector<double> residuals(static_cast<size_t>(m.residual_count()));
    auto cost_at = [&](const std::vector<double>& q) -> double {
      const double* blocks[] = {q.data()};
      if (!m(blocks, residuals.data())) return NAN;
      double c = 0;
      for (double r : residuals) c += 0.5 * r * r;
      return c;
    };
    std::vector<std::pair<double, std::vector<double>>> ranked{{cost_at(p), p}};
    result.start_costs.push_back(ranked.front().first);
    for (const auto& values : starts) {
      std::vector<double> q;
      for (size_t k = 0; k < parameters.size(); ++k) q.push_back(internal_of(parameters[k], values[k]));
      ranked.emplace_back(cost_at(q), q);
      result.start_costs.push_back(ranked.back().first);
      heartbeat({"start", static_cast<int>(ranked.size()) - 1, "cost", ranked.back().first});
    }
    std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
      return std::isfinite(a.first) && (!std::isfinite(b.first) || a.first < b.first);
    });
    fit_starts.clear();
    for (size_t k = 0; k < ranked.size() && static_cast<int>(k) < std::max(1, options.start_fits); ++k)
      fit_starts.push_back(ranked[k].second);
  }
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = 1e-4;  // well above the solver's tolerance-level noise
  result.residuals = m.residual_count();
  result.unusable_points = m.unusable_points();
  // The least-squares problem at q (bounded), on the one model: its stored solutions warm-start
  // every fit and the covariance.
  auto make_problem = [&](std::vector<double>& q, ceres::Problem& problem) {
    auto* cost = new ceres::DynamicNumericDiffCostFunction<ModelResiduals, ceres::FORWARD>(&m, ceres::DO_NOT_TAKE_OWNERSHIP, nd);
    cost->AddParameterBlock(static_cast<int>(q.size()));
    cost->SetNumResiduals(m.residual_count());
    problem.AddResidualBlock(cost, nullptr, q.data());
    for (size_t k = 0; k < parameters.size(); ++k) {
      problem.SetParameterLowerBound(q.data(), static_cast<int>(k), internal_of(parameters[k], parameters[k].lower));
      problem.SetParameterUpperBound(q.data(), static_cast<int>(k), internal_of(parameters[k], parameters[k].upper));
    }
  };
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.minimizer_progress_to_stdout = options.verbose;
  so.function_tolerance = 1e-10;
  so.parameter_tolerance = 1e-10;
  // The fit's iterations on the heartbeat (a front end's progress line).
  struct Beats : ceres::IterationCallback {
    ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
      heartbeat({"fit", it.iteration, "cost", it.cost});
      return ceres::SOLVER_CONTINUE;
    }
  } beats;
  so.callbacks.push_back(&beats);
  // One fit from each start; the lowest final cost is kept.
  ceres::Solver::Summary summary;
  bool have = false;
  for (auto q : fit_starts) {
    const std::vector<double> from = q;
    ceres::Problem trial;
    make_problem(q, trial);
    ceres::Solver::Summary s;
    ceres::Solve(so, &trial, &s);
    result.fit_costs.push_back(s.IsSolutionUsable() ? s.final_cost : NAN);
    if (s.IsSolutionUsable() && (!have || s.final_cost < summary.final_cost)) {
      have = true;
      summary = s;
      p = q;
      for (size_t k = 0; k < parameters.size(); ++k) result.initial[k] = value_of(parameters[k], from[k]);
    }
  }
  if (!have) p = fit_starts.front();
  ceres::Problem problem;
  make_problem(p, problem);
  result.converged = have && summary.termination_type == ceres::CONVERGENCE;
  result.final_cost = have ? summary.final_cost : NAN;
  result.message = have ? summary.BriefReport() : "no fit found a usable solution";
  for (size_t k = 0; k < parameters.size(); ++k) result.values.push_back(value_of(parameters[k], p[k]));
  // Uncertainties: residuals are in units of σ, so the covariance is (JᵀJ)⁻¹.
  ceres::Covariance::Options co;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks{{p.data(), p.data()}};
  const int n = static_cast<int>(p.size());
  result.standard_errors.assign(n, NAN);
  result.correlation = Eigen::MatrixXd::Constant(n, n, NAN);
  if (covariance.Compute(blocks, &problem)) {
    Eigen::MatrixXd c(n, n);
    covariance.GetCovarianceBlock(p.data(), p.data(), c.data());
    for (int i = 0; i < n; ++i)  // of the value: σ_value = value σ_ln on a log scale (first order)
      result.standard_errors[i] = std::sqrt(c(i, i)) * (parameters[i].log_scale ? result.values[i] : 1.0);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) result.correlation(i, j) = c(i, j) / std::sqrt(c(i, i) * c(j, j));
  }
  result.rms_normalised_residual = m.rms_per_field(p.data());
  result.fitted_profiles = m.fitted_profiles(p.data(), result.cold_start_difference);
  if (!options.held_out.empty()) {
    // A steady scene can have more than one solution (a dense, slow flow and a fast collisional
    // one): each held-out run starts from the fitted solution of the scene nearest to it, so the
    // prediction lies on the branch the fit matched; how far a cold solve lands from it is kept
    // with it (predicted_cold_start_difference).
    const ModelResiduals predicted(case_text, case_name, fixed_overrides, parameters, options.held_out);
    for (size_t h = 0; h < predicted.runs(); ++h) {
      Scene scene;
      try {
        scene = predicted.scene_of(h, m.overrides(p.data()));
      } catch (const CaseError&) {
        continue;  // no valid scene at the fitted values: the prediction has no solution (empty)
      }
      size_t nearest = 0;
      double best = INFINITY;
      for (size_t r = 0; r < m.runs(); ++r)
        if (const double d = scene_distance(scene, m.scene_of(r, m.overrides(p.data()))); d < best) best = d, nearest = r;
      predicted.seed(h, p.data(), m.solution_at(nearest, p.data()));
    }
    // Labelled by run even where there is one: its scores sit beside the fitted runs'.
    result.predicted_rms_normalised_residual = predicted.rms_per_field(p.data(), true);
    result.predicted_profiles = predicted.fitted_profiles(p.data(), result.predicted_cold_start_difference);
  }
  result.evaluations = m.evaluations();
  result.cold_starts = m.cold_starts();
  result.calibrated_case = case_text_with(case_text, case_name, m.overrides(p.data()));
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace gwflow
