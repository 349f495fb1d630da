// Thin front end of the OpenFOAM twin (issue 7): writes the case (foam_case.hpp), runs blockMesh
// and twoPhaseEulerFoam in chunks — resetting the p_rgh jump from the current αs between them —
// until the solid velocity stops changing, logs each chunk, and writes the last time's fields in
// the steady profiles.csv format. An (x, z) box's twin (a collapse between walls) runs to the
// case's end and is read back as the box's history.csv and bed.csv. OpenFOAM's environment is set
// here (WM_PROJECT_DIR), not by the user.
#include "foam.hpp"
#include "../../io/cli/common_options.hpp"

#include <fmt/core.h>
#include <fmt/os.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "case_input.hpp"
#include "gwflow/continuum/case_file.hpp"
#include "gwflow/continuum/foam_case.hpp"
#include "gwflow/continuum/plane2d/front.hpp"
#include "gwflow/continuum/plane2d/problem.hpp"
#include "gwflow/io/output_dir.hpp"

namespace gwflow::cli {
namespace fs = std::filesystem;

namespace {
struct FoamArgs {
  std::string case_path, out_dir;
  std::vector<std::string> sets;
  FoamOptions options;
  bool cells_given = false, until_given = false;  // --cells, --until on the command line
  bool write_only = false;
  bool verbose = false;  // -v: each chunk's last time step from twoPhaseEulerFoam's own log
  double average = 0.0;  // [s]
};

// The solver's own account of a chunk's last time step, from its log: the last "Time = ",
// "Courant Number" and "ExecutionTime" lines, on stderr (gwflow foam -v).
void print_log_summary(const fs::path& log) {
  std::ifstream in(log);
  std::string line, time, courant, execution;
  while (std::getline(in, line)) {
    if (line.rfind("Time = ", 0) == 0) time = line;
    if (line.rfind("Courant Number", 0) == 0) courant = line;
    if (line.rfind("ExecutionTime", 0) == 0) execution = line;
  }
  for (const std::string* l : {&time, &courant, &execution})
    if (!l->empty()) fmt::print(stderr, "    twoPhaseEulerFoam: {}\n", *l);
}

constexpr const char* kFoamEtc = "/usr/share/openfoam";  // Debian's openfoam package

// Runs an OpenFOAM utility in the case folder with its log; true on exit status 0. A child of its
// own (not std::system's shell) that the kernel stops when gwflow dies, so that stopping gwflow foam
// (kill, Ctrl-C) never leaves twoPhaseEulerFoam running on its own.
bool run_foam(const fs::path& dir, const std::string& utility, const std::string& log) {
  const pid_t pid = fork();
  if (pid < 0) return false;
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() == 1) _exit(127);  // the parent is already gone
    if (chdir(dir.c_str()) != 0) _exit(127);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) _exit(127);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
    setenv("WM_PROJECT_DIR", kFoamEtc, 1);
    execlp(utility.c_str(), utility.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return false;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// The time folders of a run, in time order (0 first).
std::vector<std::pair<double, fs::path>> time_folders(const fs::path& dir) {
  std::vector<std::pair<double, fs::path>> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_directory()) continue;
    const std::string n = e.path().filename().string();
    char* end = nullptr;
    const double t = std::strtod(n.c_str(), &end);
    if (end && *end == '\0' && !n.empty()) out.emplace_back(t, e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The latest time folder (a number other than 0), or "" if none.
std::string latest_time(const fs::path& dir) {
  const auto folders = time_folders(dir);
  return folders.empty() || !(folders.back().first > 0.0) ? "" : folders.back().second.filename().string();
}

void set_end_time(const fs::path& control, double end) {
  std::ifstream f(control);
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto at = text.find("endTime ");
  const auto semi = text.find(';', at);
  text.replace(at, semi - at, fmt::format("endTime {:.9g}", end));
  std::ofstream(control) << text;
}

// OpenFOAM found and the case meshed (blockMesh); false, with the error said, otherwise.
bool mesh_case(const fs::path& dir) {
  if (!fs::exists("/usr/bin/twoPhaseEulerFoam")) {
    fmt::print(stderr, "error: twoPhaseEulerFoam not found: install Debian's openfoam package (./setup.sh does)\n");
    return false;
  }
  if (!run_foam(dir, "blockMesh", "log.blockMesh")) {
    fmt::print(stderr, "error: blockMesh failed: see {}\n", (dir / "log.blockMesh").string());
    return false;
  }
  return true;
}

// The twin of an (x, z) box (a collapse between walls): written from the box's own initial state,
// run in chunks of five output intervals to the case's end (a line each), read back at every
// written time as the box's history.csv (front, grain volume) and bed.csv (each column's inventory
// and bed excess pore pressure), which tools/plot_collapse.py and the comparison read as gwflow
// run's.
int run_foam_box(const FoamArgs& a, const Scene& scene, OutputDir& folder, const fs::path& out) {
  const fs::path dir = out / "case";
  FoamOptions o = a.options;
  if (!a.until_given) o.until = scene.transient.until;
  o.write_interval = scene.transient.output_interval;
  std::vector<double> alpha;
  try {
    if (a.cells_given)
      throw CaseError("gwflow foam: an (x, z) box's twin is meshed as the box (domain.cells_x × numerics.cells): "
                      "set numerics.cells, not --cells");
    const Grid grid = Grid::make(scene.depth, scene.numerics.cells, scene.numerics.grid, scene.numerics.bed_refinement);
    const PlaneProblem problem(scene, grid);
    const TransientProblem& column = problem.column();
    const std::vector<double> y = problem.initial_state(column.state_at_rest(column.rest_temperature()));
    const int nx = problem.columns(), nz = grid.cells(), n = problem.dof();
    alpha.assign(static_cast<std::size_t>(nx) * nz, 0.0);
    for (int i = 0; i < nx; ++i) {
      const double* yi = y.data() + static_cast<std::size_t>(n) * i;
      const std::vector<double> a_i = column.solid_fractions(yi, yi[problem.index_top_volume()]);
      for (int k = 0; k < nz; ++k) alpha[static_cast<std::size_t>(k) * nx + i] = a_i[k];
    }
    write_foam_box_case(scene, alpha, dir.string(), o);
  } catch (const std::exception& e) {
    fs::remove_all(dir);
    fmt::print(stderr, "error: {}: {}\n", a.case_path, e.what());
    return 2;
  }
  folder.keep();
  fmt::print("{}: wrote the OpenFOAM case {} ({} × {} cells, Δt = {:g} s)\n", scene.name, dir.string(), scene.domain.cells_x,
             scene.numerics.cells, o.time_step);
  if (a.write_only) return 0;
  if (!mesh_case(dir)) return 1;
  const std::vector<std::string> outputs = {"history.csv", "bed.csv", "foam.json"};
  const double threshold = 0.01 * scene.domain.column_height * scene.domain.column_solid_fraction;
  const double dx = scene.domain.length / scene.domain.cells_x;
  const auto wall0 = std::chrono::steady_clock::now();
  double t = 0.0;
  const double chunk = 5.0 * o.write_interval;
  for (int c = 0; t < o.until - 1e-12; ++c) {
    const double end = std::min(o.until, t + chunk);
    set_end_time(dir / "system/controlDict", end);
    if (!run_foam(dir, "twoPhaseEulerFoam", fmt::format("log.twoPhaseEulerFoam.{}", c))) {
      fmt::print(stderr, "error: twoPhaseEulerFoam failed in the chunk ending at {:g} s: see {}\n", end,
                 (dir / fmt::format("log.twoPhaseEulerFoam.{}", c)).string());
      folder.commit(outputs);  // an earlier run's results do not stand beside this run's case
      return 1;
    }
    if (a.verbose) print_log_summary(dir / fmt::format("log.twoPhaseEulerFoam.{}", c));
    const std::string last = latest_time(dir);
    t = std::strtod(last.c_str(), nullptr);
    const FoamBoxFrame f = read_foam_box(scene, (dir / last).string());
    fmt::print("  t = {:g} s: front at {:.2f} cm ({:.0f} s wall)\n", t, 100.0 * collapse_front(f.inventory, dx, scene.domain.length, threshold),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count());
    std::fflush(stdout);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::string history = "time,front_position,solid_volume\n", bed = "time,x,inventory,bed_excess_pressure\n";
  for (const auto& [time, path] : time_folders(dir)) {
    if (time == 0.0) continue;  // the start: written by gwflow, not by the run
    const FoamBoxFrame f = read_foam_box(scene, path.string());
    double volume = 0.0;
    for (int i = 0; i < scene.domain.cells_x; ++i) {
      volume += f.inventory[i] * dx;
      bed += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g}\n", time, (i + 0.5) * dx, f.inventory[i], f.bed_excess_pressure[i]);
    }
    history += fmt::format("{:.9g},{:.9g},{:.9g}\n", time, collapse_front(f.inventory, dx, scene.domain.length, threshold), volume);
  }
  write_text(folder, "history.csv", history);
  write_text(folder, "bed.csv", bed);
  nlohmann::json j;
  j["case"] = scene.name;
  j["end_time_s"] = t;
  j["cells"] = scene.numerics.cells;
  j["cells_x"] = scene.domain.cells_x;
  j["time_step_s"] = o.time_step;
  j["output_interval_s"] = o.write_interval;
  j["wall_time_s"] = wall;
  j["front_definition"] = "where the grain inventory falls through 1 % of the column's, downslope (as gwflow run's)";
  write_text(folder, "foam.json", j.dump(2) + "\n");
  folder.commit(outputs);
  fmt::print("{}: t = {:g} s, {:.0f} s wall; wrote {}/{{history.csv,bed.csv,foam.json}}\n", scene.name, t, wall, out.string());
  return 0;
}

int run_foam_case(const FoamArgs& a) {
  const std::optional<CaseDocument> doc = cli::read_case_or_refuse(a.case_path, a.sets);
  if (!doc) return 2;
  const Scene& scene = doc->scene();
  const FoamOptions& o = a.options;
  const fs::path out = a.out_dir.empty() ? fs::path("out") / (scene.name + "_foam") : fs::path(a.out_dir);
  const fs::path dir = out / "case";
  std::optional<OutputDir> folder = prepare_output_dir(out);
  if (!folder) return 2;
  fs::remove_all(dir);
  if (scene.domain.plane2d) return run_foam_box(a, scene, *folder, out);
  try {
    write_foam_case(scene, dir.string(), o);
  } catch (const std::exception& e) {
    fs::remove_all(dir);  // a refused case leaves no folder
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  folder->keep();  // the OpenFOAM case and its logs are in it
  fmt::print("{}: wrote the OpenFOAM case {} ({} cells, Δt = {:g} s)\n", scene.name, dir.string(), o.cells, o.time_step);
  if (a.write_only) return 0;
  if (!mesh_case(dir)) return 1;
  const auto wall0 = std::chrono::steady_clock::now();
  // steady.csv, profiles.csv and foam.json are staged and committed together; a run that fails
  // part-way commits its steady.csv so far (what it did before failing) and removes an earlier
  // run's profiles.csv and foam.json, so none is read as this run's.
  auto steady_log = fmt::output_file(folder->stage("steady.csv"));
  steady_log.print("time,max_us,max_change_us,wall_s\n");
  const std::vector<std::string> outputs = {"steady.csv", "profiles.csv", "foam.json"};
  auto failed = [&] {
    steady_log.close();
    folder->commit(outputs);
    return 1;
  };
  std::vector<double> previous;
  bool steady = false;
  double t = 0.0, change = NAN;
  int chunk = 0;
  while (t < o.until - 1e-12) {
    const double end = std::min(o.until, t + o.chunk);
    set_end_time(dir / "system/controlDict", end);
    if (!run_foam(dir, "twoPhaseEulerFoam", fmt::format("log.twoPhaseEulerFoam.{}", chunk))) {
      fmt::print(stderr, "error: twoPhaseEulerFoam failed in the chunk ending at {:g} s: see {}\n", end,
                 (dir / fmt::format("log.twoPhaseEulerFoam.{}", chunk)).string());
      return failed();
    }
    if (a.verbose) print_log_summary(dir / fmt::format("log.twoPhaseEulerFoam.{}", chunk));
    const std::string last = latest_time(dir);
    t = std::strtod(last.c_str(), nullptr);
    const Profiles p = foam_profiles(scene, (dir / last).string(), o.cells);
    const auto& us = p.get("u_s");
    double umax = 0.0, dmax = 0.0;
    for (size_t i = 0; i < us.size(); ++i) {
      umax = std::max(umax, std::abs(us[i]));
      if (!previous.empty()) dmax = std::max(dmax, std::abs(us[i] - previous[i]));
    }
    change = previous.empty() ? NAN : dmax / std::max(umax, 1e-300);
    previous = us;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    steady_log.print("{:.9g},{:.9g},{:.9g},{:.3f}\n", t, umax, change, wall);
    steady_log.flush();
    fmt::print("  t = {:g} s: max u_s {:.4f} m/s, change over the chunk {:.2e} ({:.0f} s wall)\n", t, umax, change, wall);
    std::fflush(stdout);
    // The jump from the current αs, for the next chunk.
    update_pressure_jump((dir / last / "p_rgh").string(), pressure_jump(scene, p.get("alpha_s")));
    ++chunk;
    if (std::isfinite(change) && change < o.steady_tolerance) {
      steady = true;
      break;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const std::string last = latest_time(dir);
  // --average: the mean over the time folders of the last T seconds, for a run that keeps
  // oscillating (the erodible case's OpenFOAM twin) — its last time is one phase of the cycle.
  int averaged = 1;
  Profiles profiles = foam_profiles(scene, (dir / last).string(), o.cells);
  if (a.average > 0.0) {
    const char* names[] = {"alpha_s", "u_s", "u_f", "theta"};
    std::vector<std::vector<double>> sum;
    for (const char* n : names) sum.push_back(profiles.get(n));
    for (const auto& [tk, path] : time_folders(dir)) {
      if (path.filename() == last || !(tk > 0) || tk < t - a.average - 1e-9) continue;
      const Profiles pk = foam_profiles(scene, path.string(), o.cells);
      for (size_t f = 0; f < sum.size(); ++f)
        for (size_t i = 0; i < sum[f].size(); ++i) sum[f][i] += pk.get(names[f])[i];
      ++averaged;
    }
    Profiles mean;
    mean.z = profiles.z;
    for (size_t f = 0; f < sum.size(); ++f) {
      for (double& v : sum[f]) v /= averaged;
      mean.add(names[f], sum[f]);
    }
    profiles = mean;
  }
  folder->write("profiles.csv", [&](const std::string& path) { profiles.write_csv(path); });
  nlohmann::json j;
  j["case"] = scene.name;
  j["steady"] = steady;
  j["steady_criterion"] = fmt::format("max |Δu_s| over a chunk of {:g} s < {:g} × max |u_s|", o.chunk, o.steady_tolerance);
  j["end_time_s"] = t;
  j["last_change"] = std::isfinite(change) ? nlohmann::json(change) : nlohmann::json(nullptr);
  j["cells"] = o.cells;
  j["time_step_s"] = o.time_step;
  j["wall_time_s"] = wall;
  j["profiles_averaged_over_times"] = averaged;
  write_text(*folder, "foam.json", j.dump(2) + "\n");
  steady_log.close();
  folder->commit(outputs);
  fmt::print("{}: {} at t = {:g} s, {:.0f} s wall; wrote {}/{{profiles.csv,steady.csv,foam.json}}\n", scene.name,
             steady ? "steady" : "NOT steady", t, wall, out.string());
  return steady ? 0 : 1;
}
}  // namespace

void add_foam_command(CLI::App& app) {
  auto args = std::make_shared<FoamArgs>();
  auto* cmd = app.add_subcommand("foam", "write and run the OpenFOAM (twoPhaseEulerFoam) twin of a case");
  add_quiet(cmd);
  cmd->add_option("case", args->case_path, "case file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out_dir, "output folder (default out/<case>_foam)");
  cmd->add_option("--set", args->sets, "override a case key: dotted.key=value");
  cmd->add_option("--cells", args->options.cells, "cells over the depth (default 62; an (x, z) box is meshed as the box)")
      ->check(CLI::Range(4, 1000000))  // numerics.cells' range, as solve's
      ->each([args](const std::string&) { args->cells_given = true; });
  cmd->add_option("--until", args->options.until, "stop at this time at the latest [s] (default 60; an (x, z) box: the case's transient.until)")
      ->check(CLI::PositiveNumber)
      ->each([args](const std::string&) { args->until_given = true; });
  cmd->add_option("--chunk", args->options.chunk, "simulated time between resets of the p_rgh jump [s] (default 0.5)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--time-step", args->options.time_step, "fixed time step [s] (default 2e-4)")->check(CLI::PositiveNumber);
  cmd->add_option("--steady-tolerance", args->options.steady_tolerance,
                  "steady once max |Δu_s| over a chunk < this × max |u_s| (default 1e-3)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--average", args->average,
                  "profiles.csv as the mean over the time folders of the last T seconds [s] (default 0: the last time)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--write-only", args->write_only, "only write the case");
  cmd->add_flag("--verbose,-v", args->verbose, "after each chunk, its last time step from twoPhaseEulerFoam's log (on stderr)");
  cmd->callback([args]() { throw CLI::RuntimeError(run_foam_case(*args)); });
}

}  // namespace gwflow::cli
