// Thin front ends of the transient column (`gwflow run`) and of the linear stability of its
// steady state (`gwflow stability`).
#include "run.hpp"
#include "../../io/cli/common_options.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <fmt/os.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

#include "case_input.hpp"
#include "plane2d.hpp"
#include "restart.hpp"
#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/stability/long_wave.hpp"
#include "gwflow/continuum/stability/depth_modes.hpp"
#include "gwflow/continuum/stability/waves.hpp"
#include "gwflow/continuum/steady/solve.hpp"
#include "gwflow/continuum/transient/column.hpp"
#include "gwflow/io/interrupt.hpp"
#include "gwflow/io/output_dir.hpp"
#include "gwflow/io/plot.hpp"
#include "gwflow/io/progress.hpp"

namespace gwflow::cli {
namespace fs = std::filesystem;

namespace {

constexpr size_t kColumnHistoryColumns = 9;  // history.csv's columns (TransientHistory)

struct RunArgs {
  std::string case_path, out_dir;
  std::optional<int> cells;  // --cells, where given
  double until = NAN;
  std::vector<std::string> sets;
  bool from_steady = false;
  bool resume = false;
  bool long_waves_only = false;
  bool family_differences = false;
  bool plot = true;
  bool verbose = false;  // -v: the solvers' own progress (steady Newton, the integrator's steps)
  int modes = 6;
  int waves = 16;  // wavenumbers of the full model's downslope waves (0: none)
  std::string wave_top = "free_surface";  // the waves' top (waves.hpp)
  WaveOptions wave_options() const { return {wave_top == "lid" ? WaveTop::lid : WaveTop::free_surface, WaveTerms::full()}; }
  std::string wave_model() const { return wave_top == "lid" ? "full model, under a lid" : "full model, free surface"; }
};

// The case with --set and --cells (the shared prologue), and the transient's regularisation of the
// yield stress put in; nullopt where the case is refused (said on stderr).
std::optional<CaseDocument> load(const RunArgs& a) {
  std::optional<CaseDocument> doc = cli::read_case_or_refuse(a.case_path, a.sets, a.cells);
  if (!doc) return doc;
  try {
    doc->apply({fmt::format("numerics.strain_rate_regularisation={:.17g}", doc->scene().transient.strain_rate_regularisation)});
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return std::nullopt;
  }
  return doc;
}

Grid grid_of(const Scene& s) { return Grid::make(s.depth, s.numerics.cells, s.numerics.grid, s.numerics.bed_refinement); }

// The steady solver's solution of the scene (same grid), as the transient's state; `x_steady`,
// when given, receives it in the steady problem's unknowns. Where the front-following start found
// it on a grid of its own, `tp` is moved to that grid: the column runs, and is linearised, where
// the steady state lies.
bool steady_state(const Scene& scene, TransientProblem& tp, Vector& y, std::string& message,
                  Vector* x_steady = nullptr, bool verbose = false) {
  SteadyProblem sp(scene, tp.grid());
  Vector x;
  SolveOptions options;
  options.verbose = verbose;  // Newton's and the continuation's progress, as gwflow solve -v
  std::optional<StatusLine> status;
  if (!verbose) status.emplace("steady solve");
  const SolveReport r = solve_steady(sp, x, options);
  status.reset();
  if (!r.converged) {
    message = r.message;
    return false;
  }
  if (r.front_following_start) {
    tp = TransientProblem(scene, sp.grid());
    fmt::print("the steady state lies on a grid following αs's jumps ({}); the column is on it\n", r.message);
  }
  y = tp.from_steady(sp, x);
  if (x_steady) *x_steady = x;
  return true;
}

// The depth-only spectrum's outputs: spectrum.csv, modes.csv and its part of stability.json.
void write_depth_modes(const StabilityResult& r, const TransientProblem& problem, OutputDir& folder, nlohmann::json& j) {
  folder.write("spectrum.csv", [&](const std::string& path) {
    auto f = fmt::output_file(path);
    f.print("growth_rate,angular_frequency\n");
    for (const auto& l : r.eigenvalues) f.print("{:.12g},{:.12g}\n", l.real(), l.imag());
  });
  Profiles modes;
  modes.z = problem.grid().centres;
  j["equilibrium_residual"] = r.equilibrium_residual;
  j["polished_residual"] = r.polished_residual;
  j["unstable_modes"] = r.unstable;
  j["finite_eigenvalues"] = r.eigenvalues.size();
  j["leading_growth_rate_1_s"] = r.eigenvalues.empty() ? 0.0 : r.eigenvalues.front().real();
  j["leading_angular_frequency_1_s"] = r.eigenvalues.empty() ? 0.0 : r.eigenvalues.front().imag();
  for (size_t m = 0; m < r.modes.size(); ++m) {
    for (const auto& [name, v] : r.modes[m].shape.columns) modes.add(fmt::format("mode{}_{}", m, name), v);
    j["modes"].push_back({{"growth_rate_1_s", r.modes[m].rate.real()},
                          {"angular_frequency_1_s", r.modes[m].rate.imag()},
                          {"in_weak_shear", mode_in_weak_shear(problem, r.equilibrium, r.modes[m].vector)}});
  }
  folder.write("modes.csv", [&](const std::string& path) { modes.write_csv(path); });
}

// The full model's downslope waves: waves.csv (per wavenumber, the leading eigenvalue and the count
// of growing modes), waves_mode.csv (the leading mode where the growth is largest) and the summary.
nlohmann::json write_waves(const WaveDispersion& wd, const TransientProblem& problem, OutputDir& folder,
                           const RunArgs& args, std::string& line) {
  const Scene& scene = problem.scene();
  const std::string model = args.wave_model();
  folder.write("waves.csv", [&](const std::string& path) {
    auto f = fmt::output_file(path);
    f.print("wavenumber_1_m,kh,wavelength_m,growth_rate_1_s,angular_frequency_1_s,phase_speed_m_s,unstable_modes\n");
    for (const WaveSpectrum& w : wd.spectra) {
      const auto l = w.eigenvalues.front();
      f.print("{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{}\n", w.wavenumber, w.wavenumber * scene.depth,
              2.0 * M_PI / w.wavenumber, l.real(), l.imag(), w.leading_phase_speed, w.unstable);
    }
  });
  nlohmann::json j;
  j["model"] = model + ", linearised at wavenumber k (stability/waves.hpp)";
  j["top"] = args.wave_top;
  j["verdict"] = to_string(wd.verdict());
  j["wavenumbers"] = wd.spectra.size();
  j["kh_range"] = {wd.spectra.front().wavenumber * scene.depth, wd.spectra.back().wavenumber * scene.depth};
  j["unstable_wavenumbers"] = wd.unstable_wavenumbers;
  j["max_growth_rate_1_s"] = wd.max_growth_rate;
  j["most_unstable_wavenumber_1_m"] = wd.most_unstable_wavenumber;
  j["seconds"] = wd.wall_seconds;
  double kh_lo = NAN, kh_hi = NAN;
  for (const WaveSpectrum& w : wd.spectra)
    if (w.unstable > 0) {
      if (std::isnan(kh_lo)) kh_lo = w.wavenumber * scene.depth;
      kh_hi = w.wavenumber * scene.depth;
    }
  // The leading mode where the growth is largest, recomputed with its eigenvector.
  const WaveOperator op = wave_operator(problem, wd.equilibrium, wd.most_unstable_wavenumber, args.wave_options());
  const WaveSpectrum lead = wave_spectrum(op, true);
  double share = NAN;
  const Profiles mode = wave_mode_profiles(problem, op, lead.leading_vector, share);
  folder.write("waves_mode.csv", [&](const std::string& path) { mode.write_csv(path); });
  j["mode"] = {{"wavenumber_1_m", op.wavenumber},
               {"growth_rate_1_s", lead.eigenvalues.front().real()},
               {"angular_frequency_1_s", lead.eigenvalues.front().imag()},
               {"phase_speed_m_s", lead.leading_phase_speed},
               {"surface_share", share}};
  const double kh_best = wd.most_unstable_wavenumber * scene.depth;
  if (wd.unstable_wavenumbers > 0) {
    j["unstable_kh"] = {kh_lo, kh_hi};
    line = fmt::format("  downslope waves ({}, k h = {:g} … {:g}, {} wavenumbers): unstable at {} of them, "
                       "k h {:.3g} … {:.3g}; growth up to {:.4g} 1/s at k h = {:.3g} (wavelength {:.3g} m, phase speed {:.4g} m/s)\n",
                       model, wd.spectra.front().wavenumber * scene.depth, wd.spectra.back().wavenumber * scene.depth,
                       wd.spectra.size(), wd.unstable_wavenumbers, kh_lo, kh_hi, wd.max_growth_rate, kh_best,
                       2.0 * M_PI / wd.most_unstable_wavenumber, lead.leading_phase_speed);
  } else {
    line = fmt::format("  downslope waves ({}, k h = {:g} … {:g}, {} wavenumbers): stable; the least damped at k h = {:.3g}, "
                       "Re λ = {:.4g} 1/s\n",
                       model, wd.spectra.front().wavenumber * scene.depth, wd.spectra.back().wavenumber * scene.depth,
                       wd.spectra.size(), kh_best, wd.max_growth_rate);
  }
  return j;
}

// The long-wave reduction's outputs: long_wave.csv (each branch's growth rate and phase speed per
// wavenumber) and its summary for stability.json.
nlohmann::json write_long_wave(const LongWaveResult& lw, const Scene& scene, OutputDir& folder) {
  folder.write("long_wave.csv", [&](const std::string& path) {
    auto f = fmt::output_file(path);
    const size_t n = lw.rates.empty() ? 0 : lw.rates.front().size();
    f.print("wavenumber_1_m,kh");
    for (size_t j = 0; j < n; ++j) f.print(",growth_rate_{0}_1_s,phase_speed_{0}_m_s", j);
    f.print("\n");
    for (size_t w = 0; w < lw.wavenumbers.size(); ++w) {
      const double k = lw.wavenumbers[w];
      f.print("{:.12g},{:.12g}", k, k * scene.depth);
      for (const auto& l : lw.rates[w]) f.print(",{:.12g},{:.12g}", l.real(), -l.imag() / k);
      f.print("\n");
    }
  });
  auto reals = [](const std::vector<std::complex<double>>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& z : v) a.push_back(std::abs(z.imag()) > 1e-9 * std::abs(z) ? nlohmann::json(fmt::format("{:.9g}{:+.9g}i", z.real(), z.imag())) : nlohmann::json(z.real()));
    return a;
  };
  nlohmann::json j;
  j["model"] = "depth-averaged reduction with the steady family's resistance (long_wave.hpp)";
  j["froude"] = lw.froude;
  j["mean_velocity_m_s"] = lw.mean_velocity;
  j["kinematic_speeds_m_s"] = reals(lw.kinematic);
  j["characteristic_speeds_m_s"] = reals(lw.characteristic);
  j["hyperbolic"] = lw.hyperbolic;
  j["subcharacteristic"] = lw.subcharacteristic;
  j["verdict"] = to_string(lw.verdict());
  j["unstable"] = lw.unstable_wavenumbers > 0;
  j["unstable_wavenumbers"] = lw.unstable_wavenumbers;
  j["wavenumbers"] = lw.wavenumbers.size();
  j["max_growth_rate_1_s"] = lw.max_growth_rate;
  j["relaxation_rate_1_s"] = -lw.system.source_jacobian(lw.system.source_jacobian.rows() - 1, lw.system.source_jacobian.cols() - 1);
  j["relative_step"] = lw.relative_step;
  j["derivatives"] = lw.derivatives == FamilyDerivatives::tangent ? "tangent" : "differences";
  j["steady_solves"] = lw.steady_solves;
  j["continued_solves"] = lw.continued_solves;
  j["wall_time_s"] = lw.wall_seconds;
  return j;
}

int run_transient(const RunArgs& args) {
  std::optional<CaseDocument> doc = load(args);
  if (!doc) return 2;
  if (doc->scene().domain.plane2d) {
    if (!doc->scene().transient.changes.empty()) {
      fmt::print(stderr, "error: {}: 'transient.changes' is the column's; the (x, z) model (domain.model = \"plane2d\") "
                 "does not take changes during a run yet\n", args.case_path);
      return 2;
    }
    return run_plane2d(*doc, PlaneRunRequest{args.case_path, args.out_dir, args.until, args.from_steady, args.resume, args.plot,
                                             args.verbose});
  }
  if (doc->scene().is_plane_shear() && doc->scene().shear.pressure_control) {
    fmt::print(stderr, "error: {}: gwflow run takes plane shear at a fixed gap ('shear.control' = \"volume\"); a "
               "pressure-controlled upper wall would move, and the column's grid does not (gwflow solve takes it)\n",
               args.case_path);
    return 2;
  }
  std::vector<ParameterChange> changes;
  try {
    changes = parse_changes(doc->scene().transient.changes, args.case_path);
    for (const auto& ch : changes)  // refuse a bad change now, not minutes into the run
      check_transient_change(doc->scene(), doc->with({ch.set}), ch);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  Scene scene = doc->scene();
  const TransientSettings& ts = scene.transient;
  const double until = std::isnan(args.until) ? ts.until : args.until;
  if (!(until > 0.0)) {
    fmt::print(stderr, "error: --until must be > 0 s\n");
    return 2;
  }
  const fs::path out = args.out_dir.empty() ? fs::path("out") / (scene.name + "_run") : fs::path(args.out_dir);
  std::optional<OutputDir> folder = prepare_output_dir(out);
  if (!folder) return 2;
  TransientProblem problem(scene, grid_of(scene));
  Vector y;
  // The restart's parameters are the case's before any change: the changes are part of the run.
  const std::string parameters = restart_parameters(doc->scene());
  std::vector<double> times;
  std::vector<Profiles> frames;
  std::vector<std::vector<double>> history_rows;
  double start_time = 0.0;
  if (args.resume) {
    try {
      Restart r = read_restart(out, static_cast<size_t>(problem.size()), kColumnHistoryColumns, parameters, until);
      if (r.series.z_faces != problem.grid().faces)
        throw std::runtime_error("its grid is not the case's (a run from the steady state on a grid of its own)");
      y = Eigen::Map<const Vector>(r.state.data(), static_cast<Eigen::Index>(r.state.size()));
      start_time = r.time;
      history_rows = r.history;
      times = r.series.times;
      for (const auto& frame : r.series.frames) {
        Profiles p;
        p.z = problem.grid().centres;
        for (size_t f = 0; f < r.series.names.size(); ++f) p.add(r.series.names[f], frame[f]);
        frames.push_back(std::move(p));
      }
      // The changes the run had made by then, made again (each stays applied, as in the run).
      for (const auto& ch : changes)
        if (ch.time <= start_time) {
          doc->apply({ch.set});
          problem.set_scene(doc->scene());
        }
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: --resume: {}\n", e.what());
      return 2;
    }
  } else if (args.from_steady) {
    std::string msg;
    if (!steady_state(scene, problem, y, msg, nullptr, args.verbose)) {
      fmt::print(stderr, "error: --from-steady: the steady solver did not converge: {}\n", msg);
      return 1;
    }
  } else {
    y = problem.state_at_rest(problem.rest_temperature());
  }

  // Staged like every output: an interrupted or failed run leaves an earlier run's history and
  // summary together, never its own half beside them.
  auto history = fmt::output_file(folder->stage("history.csv"));
  history.print("time,mean_solid_velocity,surface_velocity,solid_discharge,fluid_discharge,kinetic_energy,"
                "fluctuation_energy,max_normal_velocity,solid_volume\n");
  auto print_row = [&](const std::vector<double>& v) {
    history.print("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.17g}\n", v[0], v[1], v[2], v[3], v[4], v[5], v[6],
                  v[7], v[8]);
  };
  for (const auto& row : history_rows) print_row(row);  // a resumed run's rows so far
  ProgressBar bar(scene.name, until, "s simulated");
  TransientOptions opt;
  opt.until = until;
  opt.output_interval = ts.output_interval;
  opt.tolerance = ts.tolerance;
  opt.steady_tolerance = ts.steady_tolerance;
  opt.changes = changes;
  // Each change stays applied: the document gains it for good, and later changes build on it.
  opt.apply_change = [&](const std::string& set, const Scene&) {
    fmt::print(stderr, "  change: {}\n", set);
    doc->apply({set});
    return doc->scene();
  };
  // The series so far as the restart keeps it: one column of cells.
  FieldSeries restart_series;
  restart_series.x_faces = {0.0, 1.0};
  restart_series.z_faces = problem.grid().faces;
  opt.start_time = start_time;
  opt.output_at_start = !args.resume;
  opt.on_output = [&](double t, const double* yy) {
    const TransientHistory h = history_of(problem, t, yy);
    history_rows.push_back({h.time, h.mean_solid_velocity, h.surface_velocity, h.solid_discharge, h.fluid_discharge,
                            h.kinetic_energy, h.fluctuation_energy, h.max_normal_velocity, h.solid_volume});
    print_row(history_rows.back());
    times.push_back(t);
    frames.push_back(problem.profiles(yy));
    restart_series.times = times;
    restart_series.names.clear();
    restart_series.frames.clear();
    for (const auto& [name, v] : frames.front().columns) restart_series.names.push_back(name);
    for (const Profiles& f : frames) {
      std::vector<std::vector<double>> fields;
      for (const auto& kv : f.columns) fields.push_back(kv.second);
      restart_series.frames.push_back(std::move(fields));
    }
    write_restart(out, restart_series, std::vector<double>(yy, yy + problem.size()), history_rows, parameters);
  };
  opt.on_progress = [&](double t) { bar.update(t); };
  // SIGINT or SIGTERM ends the run after its current step: the files are written up to there, the
  // summary says so, and the exit status is 128 + the signal's number.
  const InterruptGuard interrupts;
  // -v: the integrator's steps between outputs, on stderr (the progress line is stdout's).
  long steps_since_output = 0;
  opt.on_step = [&](double, const double*) {
    ++steps_since_output;
    return InterruptGuard::received() == 0;
  };
  if (args.verbose) {
    const auto write_output = opt.on_output;
    opt.on_output = [&, write_output](double t, const double* yy) {
      write_output(t, yy);
      fmt::print(stderr, "  IDA: t = {:.6g} s, {} internal steps since the last output\n", t, steps_since_output);
      steps_since_output = 0;
    };
  }
  TransientReport rep = integrate_transient(problem, y, opt);
  const int signal = InterruptGuard::received();
  if (signal) {
    rep.completed = false;
    rep.message = fmt::format("interrupted by {} at t = {:.6g} s", InterruptGuard::name(signal), rep.end_time);
  }
  bar.finish();
  history.close();

  // A run that stopped between output times (or before the first: no consistent start) still
  // leaves its last accepted state in the files, for a look at what went wrong.
  if (times.empty() || rep.end_time > times.back()) {
    times.push_back(rep.end_time);
    frames.push_back(problem.profiles(y.data()));
  }
  for (const auto& kv : resolved_parameters(problem.scene())) frames.front().attributes.push_back(kv);
  folder->write("profiles.h5", [&](const std::string& path) { write_profile_series_h5(path, times, frames); });
  Profiles last = frames.back();
  last.columns.resize(5);  // the steady profiles.csv columns: alpha_s, u_s, u_f, theta, p_s
  folder->write("profiles.csv", [&](const std::string& path) { last.write_csv(path); });
  nlohmann::json j;
  j["case"] = scene.name;
  j["completed"] = rep.completed;
  j["reached_steady"] = rep.reached_steady;
  j["steady_time_s"] = std::isnan(rep.steady_time) ? nlohmann::json(nullptr) : nlohmann::json(rep.steady_time);
  j["end_time_s"] = rep.end_time;
  j["steps"] = rep.steps;
  j["residual_evaluations"] = rep.residual_evaluations;
  j["jacobian_evaluations"] = rep.jacobian_evaluations;
  j["nonlinear_iterations"] = rep.nonlinear_iterations;
  j["error_test_failures"] = rep.error_test_failures;
  j["convergence_failures"] = rep.convergence_failures;
  j["restarts"] = rep.restarts;
  j["restarts_one_step_back"] = rep.restarts_one_step_back;
  j["wall_time_s"] = rep.wall_seconds;
  j["cells"] = problem.grid().cells();
  j["message"] = rep.message;
  j["interrupted"] = signal ? nlohmann::json(InterruptGuard::name(signal)) : nlohmann::json(false);
  j["resumed_from_s"] = args.resume ? nlohmann::json(start_time) : nlohmann::json(nullptr);
  nlohmann::json params;
  for (const auto& [k, v] : resolved_parameters(scene)) params[k] = v;
  j["parameters"] = params;
  write_text(*folder, "summary.json", j.dump(2) + "\n");
  if (args.plot)
    write_plot(*folder, "history.png", "plot_history.py", [&](const std::string& png) {
      return std::vector<std::string>{folder->file("history.csv"), png, scene.name, scene.transient.changes};
    });
  folder->commit({"history.csv", "profiles.h5", "profiles.csv", "summary.json", "history.png"});
  const TransientHistory h = history_of(problem, rep.end_time, y.data());
  fmt::print("{}: t = {:.4g} s in {} steps ({} residuals, {} Jacobians{}), {:.2f} s wall{}\n", scene.name, rep.end_time,
             rep.steps, rep.residual_evaluations, rep.jacobian_evaluations,
             rep.restarts ? fmt::format(", {} restarts{}", rep.restarts,
                                        rep.restarts_one_step_back
                                            ? fmt::format(" ({} from one step back)", rep.restarts_one_step_back)
                                            : "")
                          : "",
             rep.wall_seconds,
             rep.reached_steady ? fmt::format(", steady at {:.4g} s", rep.steady_time) : "");
  fmt::print("  mean u_s {:.4f} m/s, surface u_s {:.4f} m/s, solid discharge {:.4e} m²/s, max |w_s| {:.2e} m/s\n",
             h.mean_solid_velocity, h.surface_velocity, h.solid_discharge, h.max_normal_velocity);
  fmt::print("  wrote {}/{{history.csv,profiles.h5,profiles.csv,summary.json{}}} and restart.h5 (--resume goes on from it)\n",
             out.string(), args.plot ? ",history.png" : "");
  if (!rep.completed) {
    fmt::print(stderr, "error: {}\n", rep.message);
    return signal ? 128 + signal : 1;
  }
  return 0;
}

int run_stability(const RunArgs& args) {
  const std::optional<CaseDocument> doc = load(args);
  if (!doc) return 2;
  if (doc->scene().is_plane_shear()) {
    fmt::print(stderr, "error: {}: gwflow stability takes a chute (its waves run down the slope under a free "
               "surface); 'scene.kind' = \"plane_shear\" has neither\n", args.case_path);
    return 2;
  }
  const Scene& scene = doc->scene();
  if (refuse_level_chute(scene, args.case_path, "stability")) return 2;
  const fs::path out = args.out_dir.empty() ? fs::path("out") / (scene.name + "_stability") : fs::path(args.out_dir);
  std::optional<OutputDir> folder = prepare_output_dir(out);
  if (!folder) return 2;
  TransientProblem problem(scene, grid_of(scene));
  Vector y, x_steady;
  std::string msg;
  if (!steady_state(scene, problem, y, msg, &x_steady, args.verbose)) {
    fmt::print(stderr, "error: the steady solver did not converge: {}\n", msg);
    return 1;
  }
  nlohmann::json j;
  j["case"] = scene.name;
  j["cells"] = problem.grid().cells();
  j["strain_rate_regularisation"] = scene.numerics.strain_rate_regularisation;
  StabilityResult r;
  std::string check_line, sharper_line;
  if (!args.long_waves_only) {
    try {
      r = linear_stability(problem, y, args.modes);
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      return 1;
    }
    write_depth_modes(r, problem, *folder, j);
    // The same spectrum with ∂F/∂y differenced at 10× the step (depth_stability's check): a leading
    // eigenvalue that moves with it is the difference quotient's round-off, not the flow's.
    try {
      const StabilityResult q = linear_stability(problem, y, 0, true, kDepthStabilityCheckStep);
      if (!q.eigenvalues.empty()) {
        j["check_jacobian_step"] = kDepthStabilityCheckStep;
        j["check_leading_growth_rate_1_s"] = q.eigenvalues.front().real();
        j["check_unstable"] = q.unstable;
        // The sweep's verdict from the two spectra (depth_verdict): whether the leading rate is the flow's.
        const StabilityVerdict verdict = r.eigenvalues.empty()
                                             ? StabilityVerdict::unresolved
                                             : depth_verdict(r.unstable, r.eigenvalues.front().real(), q.unstable,
                                                             q.eigenvalues.front().real());
        j["verdict"] = to_string(verdict);
        // Unstable: whether the leading rate is the flow's or the regularised plug's (it grows as
        // Ŝ_r → 0), from the same flow at a sharper Ŝ_r (depth_stability's sharper_growth_rate).
        if (verdict == StabilityVerdict::unstable) {
          std::string why;
          const double sharper = sharper_regularisation_growth_rate(SteadyProblem(scene, problem.grid()), x_steady, why);
          j["sharper_regularisation"] = {{"strain_rate_regularisation", scene.numerics.strain_rate_regularisation / kSharperRegularisation},
                                         {"leading_growth_rate_1_s", why.empty() ? nlohmann::json(sharper) : nlohmann::json(nullptr)},
                                         {"error", why}};
          sharper_line = why.empty() ? fmt::format("  at Ŝ_r / √10 = {:g} 1/s: leading Re λ = {:.5g} 1/s ({:.3g}× the rate at Ŝ_r)\n",
                                                   scene.numerics.strain_rate_regularisation / kSharperRegularisation,
                                                   sharper, sharper / r.eigenvalues.front().real())
                                     : fmt::format("  at Ŝ_r / √10: not computed ({})\n", why);
        }
        check_line = fmt::format("  check, ∂F/∂y differenced at {:g} instead of {:g}: {} unstable; leading Re λ = {:.5g} 1/s; "
                                 "verdict from both: {}\n",
                                 kDepthStabilityCheckStep, kStabilityJacobianStep, q.unstable,
                                 q.eigenvalues.front().real(), to_string(verdict));
      }
    } catch (const std::exception& e) {
      check_line = fmt::format("  check, ∂F/∂y differenced at {:g}: not computed ({})\n", kDepthStabilityCheckStep, e.what());
    }
  }
  // Downslope wavenumbers k > 0: the long-wave reduction on the same steady flow.
  // A standing column has none (said, not an error); any other failure of theirs is (exit 1).
  std::string long_wave_error, column_stands;
  LongWaveResult lw;
  try {
    LongWaveOptions lo;
    if (args.family_differences) lo.derivatives = FamilyDerivatives::differences;
    lw = long_wave_stability(SteadyProblem(scene, problem.grid()), x_steady, lo);
    j["long_wave"] = write_long_wave(lw, scene, *folder);
  } catch (const ColumnStands& e) {
    column_stands = e.what();
    j["long_wave"] = {{"error", column_stands}};
  } catch (const std::exception& e) {
    long_wave_error = e.what();
    j["long_wave"] = {{"error", long_wave_error}};
  }
  // Downslope waves in the full model (not the reduction): the same column at wavenumber k.
  std::string waves_line, waves_error;
  if (!args.long_waves_only && args.waves > 0 && !problem.terms().fluid_phase) {
    j["waves"] = {{"error", "dry scene: no free surface in the model (wave_stability.hpp)"}};
    waves_line = "  downslope waves (full model): not computed for a dry scene (its top is the lid over a dilute atmosphere, no free surface)\n";
  } else if (!args.long_waves_only && args.waves > 0) {
    try {
      const WaveDispersion wd = wave_dispersion(problem, y, default_wavenumbers(scene.depth, scene.grains.diameter, args.waves),
                                                args.wave_options());
      j["waves"] = write_waves(wd, problem, *folder, args, waves_line);
    } catch (const std::exception& e) {
      waves_error = e.what();
      j["waves"] = {{"error", waves_error}};
      waves_line = fmt::format("  downslope waves (full model): not computed ({})\n", waves_error);
    }
  }
  // Every file staged and renamed over its name together; an earlier run's file this run did not
  // write (a depth spectrum beside a --long-waves-only run, waves of a dry scene) is removed, so
  // none is read as this run's. The figure reads the committed files, and is committed after them.
  write_text(*folder, "stability.json", j.dump(2) + "\n");
  folder->commit({"spectrum.csv", "modes.csv", "waves.csv", "waves_mode.csv", "long_wave.csv", "stability.json"});
  if (args.plot)
    write_plot(*folder, "stability.png", "plot_stability.py",
               [&](const std::string& png) { return std::vector<std::string>{out.string(), scene.name, png}; });
  folder->commit({"stability.png"});
  if (!args.long_waves_only)
    fmt::print("{}: {} finite eigenvalues, {} unstable; leading λ = {:.5g} {:+.5g}i 1/s (equilibrium residual {:.1e})\n",
               scene.name, r.eigenvalues.size(), r.unstable, j["leading_growth_rate_1_s"].get<double>(),
               j["leading_angular_frequency_1_s"].get<double>(), r.equilibrium_residual);
  if (!args.long_waves_only && !r.modes.empty())
    fmt::print("  the leading mode's share in the weakly sheared cells (below {:g} Ŝ_r = {:g} 1/s): {:.3f}\n", kWeakShearRate,
               kWeakShearRate * scene.numerics.strain_rate_regularisation, j["modes"][0]["in_weak_shear"].get<double>());
  if (!args.long_waves_only) fmt::print("{}{}", check_line, sharper_line);
  if (args.long_waves_only)
    fmt::print("{}: long waves only (no depth-only spectrum)\n", scene.name);
  if (!column_stands.empty())
    fmt::print("  long waves (depth-averaged): none — {}\n", column_stands);
  if (long_wave_error.empty() && column_stands.empty()) {
    auto speeds = [](const std::vector<std::complex<double>>& v) {
      std::string t;
      for (const auto& z : v) t += fmt::format("{}{:.4g}", t.empty() ? "" : ", ", z.real());
      return t;
    };
    const StabilityVerdict verdict = lw.verdict();
    fmt::print("  long waves (depth-averaged, k h = 1e-3 … 1e3): Fr = {:.3g}; kinematic speed {} m/s, characteristic {} m/s: {}\n",
               lw.froude, speeds(lw.kinematic), speeds(lw.characteristic),
               verdict == StabilityVerdict::unstable ? fmt::format("unstable (growth up to {:.4g} 1/s)", lw.max_growth_rate)
               : verdict == StabilityVerdict::stable ? std::string("stable")
                                     : std::string("no answer — the reduction is not hyperbolic at this flow (complex characteristic speeds)"));
  }
  fmt::print("{}", waves_line);
  // What this run wrote, as its folder recorded it (a dry scene's waves, say, are not among them).
  fmt::print("  wrote {}/{{{}}}\n", out.string(), fmt::join(folder->written(), ","));
  if (!long_wave_error.empty()) {
    fmt::print(stderr, "error: {}\n", long_wave_error);
    return 1;
  }
  return 0;
}

void common_options(CLI::App* cmd, RunArgs& a, const std::string& folder_suffix) {
  cmd->add_option("case", a.case_path, "case file (TOML)")->required();
  cmd->add_option("--out", a.out_dir, "output folder (default out/<case name>" + folder_suffix + "/)");
  cmd->add_option_function<int>(
      "--cells", [&a](const int& n) { a.cells = n; }, "number of cells (overrides numerics.cells)");
  cmd->add_option("--set", a.sets, "override a case key: dotted.key=value (repeatable)");
  add_no_plot(cmd, a.plot, "the figure");
  add_quiet(cmd);
  cmd->add_flag("--verbose,-v", a.verbose,
                "the solvers' own progress on stderr: the steady solver's Newton and continuation (stability, run --from-steady), "
                "the integrator's steps per output (run; the (x, z) box: PETSc's TS and SNES monitors)");
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "transient column from rest (or from the steady state): history and profiles in time; "
                                        "a domain.model = \"plane2d\" case: the (x, z) box on PETSc (mpirun -np N: N ranks)");
  common_options(cmd, *args, "_run");
  cmd->add_option("--until", args->until, "end time [s] (overrides transient.until)")
      ->check(CLI::Validator(
          [](std::string& text) {
            const double t = std::strtod(text.c_str(), nullptr);
            return std::isfinite(t) && t > 0.0 ? std::string() : std::string("must be a finite time > 0 s");
          },
          "TIME > 0"));
  cmd->add_flag("--from-steady", args->from_steady, "start from the steady solver's solution instead of rest");
  cmd->add_flag("--resume", args->resume, "go on from the output folder's restart.h5 (written at every output time) to --until");
  cmd->callback([args]() { throw CLI::RuntimeError(run_transient(*args)); });
}

void add_stability_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("stability", "linear stability of the steady uniform flow: depth-only modes, downslope waves in the full model, and long waves (depth-averaged)");
  common_options(cmd, *args, "_stability");
  cmd->add_option("--modes", args->modes, "number of leading modes written to modes.csv (default 6)")->check(CLI::Range(0, 100000));
  cmd->add_flag("--long-waves-only", args->long_waves_only,
                "only the long downslope waves of the depth-averaged reduction (the steady solve and ~10 ms: no depth-only "
                "spectrum, no full-model waves), e.g. for a slope scan");
  cmd->add_option("--waves", args->waves,
                  "downslope waves in the full model at this many wavenumbers, k h log-spaced from 1e-3 to 1e2 or to a "
                  "wavelength of 10 grain diameters, whichever is longer (0: none; default 16)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--top", args->wave_top,
                  "the full model's waves: under the water's free surface, or under a lid (the (x, z) box's top: "
                  "docs/plane2d.md) [free_surface]")
      ->check(CLI::IsMember({"free_surface", "lid"}));
  cmd->add_flag("--family-differences", args->family_differences,
                "long waves: the steady family's derivatives by solved neighbours at ±0.1 % (the check), not by its "
                "tangent at the flow");
  cmd->callback([args]() { throw CLI::RuntimeError(run_stability(*args)); });
}

}  // namespace gwflow::cli
