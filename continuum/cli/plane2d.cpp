// Thin front end of the (x, z) model (`gwflow run` on a case with domain.model = "plane2d";
// `mpirun -np N gwflow run …` shares its columns among N ranks): the start, the run, and its
// files — history.csv, fields.h5 + fields.xmf (ParaView), snapshot.csv and snapshot.png, summary.json.
#include "plane2d.hpp"
#include "restart.hpp"

#include <fmt/core.h>
#include <fmt/os.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <optional>

#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/plane2d/integrate.hpp"
#include "gwflow/continuum/plane2d/linear_waves.hpp"
#include "gwflow/continuum/stability/depth_modes.hpp"
#include "gwflow/continuum/stability/waves.hpp"
#include "gwflow/continuum/steady/solve.hpp"
#include "gwflow/io/field_series.hpp"
#include "gwflow/io/interrupt.hpp"
#include "gwflow/io/output_dir.hpp"
#include "gwflow/io/plot.hpp"
#include "gwflow/io/progress.hpp"

namespace gwflow::cli {
namespace fs = std::filesystem;

namespace {
constexpr const char* kFieldNames[] = {"alpha_s", "u_s", "u_f", "theta", "p_s", "w_s", "p_f_excess"};

// The cell-centred fields of every column (kFieldNames, Nz × Nx, x fastest). p_f_excess [Pa] is
// the fluid pressure less its hydrostatic part below h: the lid's pressure (the mean of the column's
// two faces', relative to the first face's, which fixes its level) or under a free surface
// ρf g cosθ η, plus the non-hydrostatic P.
std::vector<std::vector<double>> fields_of(const PlaneProblem& p, const std::vector<double>& state) {
  const TransientProblem& col = p.column();
  const int N = col.grid().cells(), nx = p.columns(), n = p.dof();
  const bool wet = col.terms().fluid_phase;
  std::vector<std::vector<double>> out(std::size(kFieldNames), std::vector<double>(static_cast<size_t>(N) * nx));
  for (int i = 0; i < nx; ++i) {
    const double* y = state.data() + static_cast<size_t>(n) * i;
    const auto c = col.cell_states(y, y[p.index_top_volume()]);
    const auto a = col.solid_fractions(y, y[p.index_top_volume()]);
    const double* left = state.data() + static_cast<size_t>(n) * ((i + nx - 1) % nx);
    const double left_lid = i == 0 && p.walls() ? 0.0 : left[p.index_lid_pressure()];  // the left wall's is the level
    const double lid = 0.5 * (y[p.index_lid_pressure()] + left_lid) * p.top_pressure_scale();
    for (int k = 0; k < N; ++k) {
      const size_t at = static_cast<size_t>(k) * nx + i;
      out[6][at] = wet ? lid + y[p.index_nonhydrostatic_pressure(k)] * p.lid_pressure_scale() : NAN;
      const double w_top = p.free_surface() ? y[p.index_surface_normal_velocity()] : 0.0;
      const double w_lo = k > 0 ? y[col.index_ws(k)] : 0.0, w_hi = k + 1 < N ? y[col.index_ws(k + 1)] : w_top;
      out[0][at] = a[k];
      out[1][at] = c[k].us;
      out[2][at] = wet ? c[k].uf : NAN;
      out[3][at] = c[k].theta;
      out[4][at] = c[k].pressure;
      out[5][at] = 0.5 * (w_lo + w_hi);
    }
  }
  return out;
}
// A history row as numbers (restart.h5's `history`, one row per output time) and back.
constexpr int kHistoryColumns = 15;
std::vector<double> history_numbers(const PlaneHistory& h) {
  return {h.time, h.solid_volume, h.fluid_volume, h.solid_discharge, h.fluid_discharge, h.kinetic_energy,
          h.fluctuation_energy, h.inventory_min, h.inventory_max, h.max_normal_velocity, h.mode_amplitude, h.mode_phase,
          h.surface_min, h.surface_max, h.front_position};
}
PlaneHistory history_row(const double* v) {
  PlaneHistory h;
  h.time = v[0];
  h.solid_volume = v[1];
  h.fluid_volume = v[2];
  h.solid_discharge = v[3];
  h.fluid_discharge = v[4];
  h.kinetic_energy = v[5];
  h.fluctuation_energy = v[6];
  h.inventory_min = v[7];
  h.inventory_max = v[8];
  h.max_normal_velocity = v[9];
  h.mode_amplitude = v[10];
  h.mode_phase = v[11];
  h.surface_min = v[12];
  h.surface_max = v[13];
  h.front_position = v[14];
  return h;
}
void print_history(fmt::ostream& f, const PlaneHistory& h) {
  f.print("{:.9g},{:.17g},{:.17g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", h.time,
          h.solid_volume, h.fluid_volume, h.solid_discharge, h.fluid_discharge, h.kinetic_energy, h.fluctuation_energy,
          h.inventory_min, h.inventory_max, h.max_normal_velocity, h.mode_amplitude, h.mode_phase, h.surface_min, h.surface_max,
          h.front_position);
}

// The perturbation's mode as the run gave it: the least-squares slopes of ln |a| and of its
// (unwrapped) phase over the outputs of the run's second half, a the inventory's Fourier
// coefficient at k (PlaneHistory::mode_amplitude): a growth rate [1/s] and a phase speed
// −(dφ/dt)/k [m/s]; NaN with fewer than three outputs there or no mode to follow.
struct MeasuredMode {
  double growth_rate = NAN, phase_speed = NAN, from = NAN, to = NAN;
};
MeasuredMode measured_mode(const std::vector<PlaneHistory>& rows, double wavenumber) {
  MeasuredMode m;
  if (rows.size() < 3) return m;
  const double half = 0.5 * (rows.front().time + rows.back().time);
  std::vector<double> t, ln_a, phase;
  double unwrap = 0.0;
  for (size_t q = 0; q < rows.size(); ++q) {
    if (q > 0) {
      const double d = rows[q].mode_phase - rows[q - 1].mode_phase;
      unwrap -= 2.0 * M_PI * std::round(d / (2.0 * M_PI));
    }
    if (rows[q].time < half || !(rows[q].mode_amplitude > 0.0)) continue;
    t.push_back(rows[q].time);
    ln_a.push_back(std::log(rows[q].mode_amplitude));
    phase.push_back(rows[q].mode_phase + unwrap);
  }
  if (t.size() < 3) return m;
  auto slope = [&](const std::vector<double>& v) {
    const double n = static_cast<double>(t.size());
    double st = 0, sv = 0, stt = 0, stv = 0;
    for (size_t q = 0; q < t.size(); ++q) {
      st += t[q];
      sv += v[q];
      stt += t[q] * t[q];
      stv += t[q] * v[q];
    }
    return (n * stv - st * sv) / (n * stt - st * st);
  };
  m.growth_rate = slope(ln_a);
  m.phase_speed = -slope(phase) / wavenumber;
  m.from = t.front();
  m.to = t.back();
  return m;
}

// What linear theory says of the perturbation's wave about the steady flow the run started from:
// the box's own least damped mode at k (plane2d/linear_waves.hpp), its limit as Δx → 0 (the wave
// analysis under the box's top: the lid, or the free surface) and, for comparison, the full
// model's under the water's free surface (stability/waves.hpp). Rank 0 calls it after the run.
nlohmann::json predicted_mode(const PlaneProblem& problem, const Vector& steady_column, double wavenumber) {
  nlohmann::json j;
  try {
    double given = 0.0, residual = 0.0;
    const Vector eq = polished_equilibrium(problem.column(), steady_column, given, residual);
    auto entry = [&](const WaveSpectrum& w) {
      const std::complex<double> l = w.eigenvalues.front();
      return nlohmann::json{{"growth_rate_1_s", l.real()}, {"phase_speed_m_s", -l.imag() / wavenumber}};
    };
    j["box"] = entry(wave_spectrum(plane_wave_operator(problem, eq, wavenumber)));
    const WaveTop top = problem.free_surface() ? WaveTop::free_surface : WaveTop::lid;
    j["box_limit"] = entry(wave_spectrum(wave_operator(problem.column(), eq, wavenumber, {top, WaveTerms::full()})));
    j["free_surface_full_model"] = entry(wave_spectrum(wave_operator(problem.column(), eq, wavenumber)));
  } catch (const std::exception& e) {
    j["error"] = e.what();
  }
  return j;
}

}  // namespace

int run_plane2d(CaseDocument& doc, const PlaneRunRequest& request) {
  PetscSession petsc;
  const bool root = petsc.rank() == 0;
  Scene scene = doc.scene();
  if (request.from_steady) scene.domain.start_from_steady = true;
  const fs::path out = request.out_dir.empty() ? fs::path("out") / (scene.name + "_run") : fs::path(request.out_dir);
  std::optional<OutputDir> folder = root ? prepare_output_dir(out) : std::nullopt;
  if (!petsc.all(!root || folder.has_value())) return 2;
  const int reach = PlaneProblem::x_reach(scene.domain);
  if (scene.domain.cells_x < reach * petsc.size()) {
    if (root)
      fmt::print(stderr, "error: {}: 'domain.cells_x' = {} cannot be shared among {} ranks (each takes {} column{} at least: "
                 "the rows reach {} each way)\n", request.case_path, scene.domain.cells_x, petsc.size(), reach, reach > 1 ? "s" : "", reach);
    return 2;
  }
  const Grid grid = Grid::make(scene.depth, scene.numerics.cells, scene.numerics.grid, scene.numerics.bed_refinement);
  const PlaneProblem problem(scene, grid);
  const TransientProblem& column = problem.column();
  const double until = std::isnan(request.until) ? scene.transient.until : request.until;
  std::vector<double> state;
  std::optional<Vector> steady_column;  // the steady flow the run started from, if it did
  FieldSeries series;
  std::vector<PlaneHistory> rows;
  double start_time = 0.0;
  if (request.resume) {  // every rank reads the restart: the state, and rank 0 the series so far
    try {
      Restart r = read_restart(out, static_cast<size_t>(problem.columns()) * problem.dof(), kHistoryColumns,
                               restart_parameters(scene), until);
      series = std::move(r.series);
      state = std::move(r.state);
      for (const auto& row : r.history) rows.push_back(history_row(row.data()));
      start_time = r.time;
    } catch (const std::exception& e) {
      if (root) fmt::print(stderr, "error: --resume: {}\n", e.what());
      return 2;
    }
  } else try {
    Vector start = column.state_at_rest(column.rest_temperature());
    if (scene.domain.start_from_steady) {  // every rank solves the same steady problem
      SteadyProblem sp(scene, grid);
      Vector x;
      std::optional<StatusLine> status;
      if (root) status.emplace("steady start");
      const SolveReport r = solve_steady(sp, x);
      status.reset();
      if (!r.converged || r.front_following_start) {
        if (root)
          fmt::print(stderr, "error: domain.initial = \"steady\": {}\n",
                     r.converged ? "the steady state lies on a grid of its own (front-following start); start from rest"
                                 : "the steady solver did not converge: " + r.message);
        return 1;
      }
      start = column.from_steady(sp, x);
      steady_column = start;
    }
    state = problem.initial_state(start);
  } catch (const std::invalid_argument& e) {
    if (root) fmt::print(stderr, "error: {}: {}\n", request.case_path, e.what());
    return 2;
  }

  if (!request.resume) {
    series.x_faces.resize(problem.columns() + 1);
    for (int i = 0; i <= problem.columns(); ++i) series.x_faces[i] = i * problem.dx();
    series.z_faces = grid.faces;
    series.names.assign(std::begin(kFieldNames), std::end(kFieldNames));
  }
  std::optional<fmt::ostream> history;
  if (root) {
    history.emplace(fmt::output_file(folder->stage("history.csv")));
    history->print("time,solid_volume,fluid_volume,solid_discharge,fluid_discharge,kinetic_energy,fluctuation_energy,"
                   "inventory_min,inventory_max,max_normal_velocity,mode_amplitude,mode_phase,surface_min,surface_max,front_position\n");
    for (const PlaneHistory& h : rows) print_history(*history, h);  // a resumed run's rows so far
  }
  std::optional<ProgressBar> bar;
  if (root) bar.emplace(scene.name, until, "s simulated");
  PlaneOptions opt;
  opt.start_time = start_time;
  opt.output_at_start = !request.resume;
  opt.until = until;
  opt.output_interval = scene.transient.output_interval;
  opt.tolerance = scene.transient.tolerance;
  opt.linear_solver = scene.domain.linear_solver;
  opt.step_controller = scene.domain.step_controller;
  opt.verbose = request.verbose;
  // At every output time the restart (the state, and the series and history so far) is rewritten
  // whole and renamed over the last one: a run killed at any moment leaves a complete restart.
  const std::string parameters = restart_parameters(scene);
  opt.on_output = [&](double t, const std::vector<double>& st) {
    const PlaneHistory h = plane_history(problem, t, st);
    rows.push_back(h);
    print_history(*history, h);
    series.times.push_back(t);
    series.frames.push_back(fields_of(problem, st));
    std::vector<std::vector<double>> numbers;
    for (const PlaneHistory& r : rows) numbers.push_back(history_numbers(r));
    write_restart(out, series, st, numbers, parameters);
  };
  opt.on_progress = [&](double t) { bar->update(t); };
  const InterruptGuard interrupts;
  opt.keep_going = [] { return InterruptGuard::received() == 0; };
  PlaneReport rep;
  try {
    rep = integrate_plane(problem, state, opt);
  } catch (const std::exception& e) {
    if (root) fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  const int signal = InterruptGuard::received();
  if (!root) return rep.completed ? 0 : (signal ? 128 + signal : 1);
  bar->finish();
  history->close();
  if (series.times.empty() || rep.end_time > series.times.back()) {
    series.times.push_back(rep.end_time);
    series.frames.push_back(fields_of(problem, state));
    rows.push_back(plane_history(problem, rep.end_time, state));
  }
  folder->write("fields.h5", [&](const std::string& path) { write_field_series_h5(path, series); });
  write_text(*folder, "fields.xmf", field_series_xdmf("fields.h5", series));
  folder->write("snapshot.csv", [&](const std::string& path) {
    auto f = fmt::output_file(path);
    f.print("x,z");
    for (const char* name : kFieldNames) f.print(",{}", name);
    f.print("\n");
    const auto& last = series.frames.back();
    for (int k = 0; k < grid.cells(); ++k)
      for (int i = 0; i < problem.columns(); ++i) {
        f.print("{:.9g},{:.9g}", problem.x_centre(i), grid.centres[k]);
        for (const auto& field : last) f.print(",{:.9g}", field[static_cast<size_t>(k) * problem.columns() + i]);
        f.print("\n");
      }
  });
  // bed.csv: per output time and column, the grain inventory and the bed's excess fluid pressure
  // (what a collapse's front and its pore-pressure probes are read from: tools/plot_collapse.py).
  folder->write("bed.csv", [&](const std::string& path) {
    auto f = fmt::output_file(path);
    f.print("time,x,inventory,bed_excess_pressure\n");
    const int nx = problem.columns();
    for (size_t q = 0; q < series.times.size(); ++q) {
      const auto& frame = series.frames[q];
      for (int i = 0; i < nx; ++i) {
        double inventory = 0.0;
        for (int k = 0; k < grid.cells(); ++k) inventory += frame[0][static_cast<size_t>(k) * nx + i] * grid.widths[k];
        f.print("{:.9g},{:.9g},{:.9g},{:.9g}\n", series.times[q], problem.x_centre(i), inventory, frame[6][i]);
      }
    }
  });
  if (rows.empty()) rows.push_back(plane_history(problem, rep.end_time, state));
  const PlaneHistory& first = rows.front();
  const PlaneHistory& last = rows.back();
  const double cell_steps = static_cast<double>(problem.columns()) * grid.cells() * rep.steps;
  nlohmann::json j;
  j["case"] = scene.name;
  j["model"] = problem.walls()          ? "plane2d: a closed box between two walls, under a lid (docs/plane2d.md)"
               : problem.free_surface() ? "plane2d: periodic along x, under a linear free surface (docs/plane2d.md)"
                                        : "plane2d: periodic along x, under a lid (docs/plane2d.md)";
  j["boundary_x"] = problem.walls() ? "walls" : "periodic";
  j["top"] = problem.free_surface() ? "free_surface" : "lid";
  j["completed"] = rep.completed;
  j["end_time_s"] = rep.end_time;
  j["columns"] = problem.columns();
  j["cells"] = grid.cells();
  j["ranks"] = rep.ranks;
  j["steps"] = rep.steps;
  j["rejected_steps"] = rep.rejected_steps;
  j["nonlinear_iterations"] = rep.nonlinear_iterations;
  j["nonlinear_failures"] = rep.nonlinear_failures;
  j["linear_iterations"] = rep.linear_iterations;
  j["residual_evaluations"] = rep.residual_evaluations;
  j["jacobian_evaluations"] = rep.jacobian_evaluations;
  j["wall_time_s"] = rep.wall_seconds;
  j["cell_steps_per_second"] = rep.wall_seconds > 0 ? cell_steps / rep.wall_seconds : 0.0;
  j["solid_volume_m2"] = {first.solid_volume, last.solid_volume};
  j["solid_volume_relative_change"] = (last.solid_volume - first.solid_volume) / first.solid_volume;
  j["fluid_volume_relative_change"] = (last.fluid_volume - first.fluid_volume) / first.fluid_volume;
  j["inventory_amplitude_m"] = {0.5 * (first.inventory_max - first.inventory_min), 0.5 * (last.inventory_max - last.inventory_min)};
  j["solid_discharge_m2_s"] = last.solid_discharge;
  if (scene.domain.start_from_column)
    j["collapse"] = {{"front_position_m", {first.front_position, last.front_position}},
                     {"column_length_m", scene.domain.column_length},
                     {"front_definition", "where the grain inventory falls through 1 % of the column's, downslope"}};
  if (problem.free_surface()) j["surface_amplitude_m"] = {0.5 * (first.surface_max - first.surface_min), 0.5 * (last.surface_max - last.surface_min)};
  const double wavenumber = 2.0 * M_PI * scene.domain.perturbation_wavelengths / scene.domain.length;
  const MeasuredMode mode = measured_mode(rows, wavenumber);
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  j["perturbation_mode"] = {{"wavenumber_1_m", wavenumber},
                            {"measured", {{"growth_rate_1_s", number(mode.growth_rate)},
                                          {"phase_speed_m_s", number(mode.phase_speed)},
                                          {"over_s", {number(mode.from), number(mode.to)}}}}};
  // The linear waves are those of the periodic box (a wave e^{ikx} is not a mode between walls).
  if (steady_column && column.terms().fluid_phase && !problem.walls())
    j["perturbation_mode"]["linear_theory"] = predicted_mode(problem, *steady_column, wavenumber);
  j["message"] = rep.message;
  j["resumed_from_s"] = request.resume ? nlohmann::json(start_time) : nlohmann::json(nullptr);
  j["interrupted"] = signal ? nlohmann::json(InterruptGuard::name(signal)) : nlohmann::json(false);
  nlohmann::json params;
  for (const auto& [k, v] : resolved_parameters(scene)) params[k] = v;
  j["parameters"] = params;
  write_text(*folder, "summary.json", j.dump(2) + "\n");
  if (request.plot)
    write_plot(*folder, "snapshot.png", "plot_plane2d.py", [&](const std::string& png) {
      return std::vector<std::string>{folder->file("snapshot.csv"), folder->file("history.csv"), png, scene.name};
    });
  if (request.plot && scene.domain.start_from_column)  // the collapse's front and pore pressures in time
    write_plot(*folder, "collapse.png", "plot_collapse.py", [&](const std::string& png) {
      return std::vector<std::string>{folder->file("history.csv"), folder->file("bed.csv"), png, scene.name,
                                      fmt::format("{:.9g}", scene.domain.column_length)};
    });
  folder->commit({"history.csv", "fields.h5", "fields.xmf", "snapshot.csv", "bed.csv", "summary.json", "snapshot.png", "collapse.png"});
  fmt::print("{}: t = {:.4g} s on {} × {} cells, {} rank{}: {} steps ({} rejected, {} Jacobians), {:.2f} s wall, {:.3g} cell-steps/s\n",
             scene.name, rep.end_time, problem.columns(), grid.cells(), rep.ranks, rep.ranks > 1 ? "s" : "", rep.steps,
             rep.rejected_steps, rep.jacobian_evaluations, rep.wall_seconds, j["cell_steps_per_second"].get<double>());
  fmt::print("  grains' volume {:.6g} → {:.6g} m² (relative change {:.2e}); inventory amplitude {:.3g} → {:.3g} m; "
             "solid discharge {:.4e} m²/s\n", first.solid_volume, last.solid_volume,
             j["solid_volume_relative_change"].get<double>(), 0.5 * (first.inventory_max - first.inventory_min),
             0.5 * (last.inventory_max - last.inventory_min), last.solid_discharge);
  if (problem.free_surface()) {
    fmt::print("  surface amplitude {:.3g} → {:.3g} m (h = {:.4g} m)\n", 0.5 * (first.surface_max - first.surface_min),
               0.5 * (last.surface_max - last.surface_min), scene.depth);
    // The linear free surface keeps the mixture's volume exactly and the grains' to second order
    // in the surface's amplitude: their drift measures how far the run is past the linearisation.
    const double drift = std::abs(j["solid_volume_relative_change"].get<double>());
    if (drift > 1e-3)
      fmt::print(stderr, "warning: the grains' volume drifted by {:.2e} of itself: the surface's amplitude is past what the "
                 "linear free surface keeps (docs/plane2d.md, \"The free surface\")\n", drift);
  }
  if (std::isfinite(mode.growth_rate) && !problem.walls()) {  // between walls e^{ikx} is no mode of the box
    std::string theory;
    const nlohmann::json& lt = j["perturbation_mode"].value("linear_theory", nlohmann::json::object());
    if (lt.contains("box"))
      theory = fmt::format("; linear theory about the steady flow: the box's {:.4g} 1/s and {:.4g} m/s, as Δx → 0 {:.4g} 1/s, "
                           "the full model under a free surface {:.4g} 1/s",
                           lt["box"]["growth_rate_1_s"].get<double>(), lt["box"]["phase_speed_m_s"].get<double>(),
                           lt["box_limit"]["growth_rate_1_s"].get<double>(),
                           lt["free_surface_full_model"]["growth_rate_1_s"].get<double>());
    fmt::print("  perturbation's mode (k = {:.4g} 1/m), t = {:.3g} … {:.3g} s: growth rate {:.4g} 1/s, phase speed {:.4g} m/s{}\n",
               wavenumber, mode.from, mode.to, mode.growth_rate, mode.phase_speed, theory);
  }
  fmt::print("  wrote {}/{{history.csv,fields.h5,fields.xmf,snapshot.csv,bed.csv,summary.json{}}} and restart.h5 (--resume goes on from it)\n",
             out.string(), request.plot ? (scene.domain.start_from_column ? ",snapshot.png,collapse.png" : ",snapshot.png") : "");
  if (!rep.completed) {
    fmt::print(stderr, "error: {}\n", rep.message);
    return signal ? 128 + signal : 1;
  }
  return 0;
}

}  // namespace gwflow::cli
