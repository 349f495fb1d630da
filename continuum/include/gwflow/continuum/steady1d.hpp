#pragma once
// Steady uniform flow down an incline as a 1D boundary-value problem (NOTES.md, "Steady uniform
// flow"): the residual and Jacobian over a depth grid (SteadyProblem) and the method that solves
// it (solve_steady: Newton's method from an easy scene, pseudo-arclength continuation to the
// scene asked for).
//
// Unknowns, per cell i: ln P_i (granular pressure at the cell's lower face), u_s, u_f (wet only),
// ln Θ; then ln P_N (top face), and at the bed the grains' slip velocity u_w and ln Θ_w.
// The pressure lives on faces so that each cell's weight is balanced exactly, P_i − P_{i+1} =
// (ρs − ρf) g cosθ αs,i Δz_i, and the inventory Σ αs,i Δz_i = α0 h reads P_0 − P_N = (ρs−ρf) g cosθ α0 h.
// αs,i follows from inverting p_s(αs, Θ_i) = √(P_i P_{i+1}), so iterates stay in (0, α_max);
// the geometric mean keeps P > 0 for any Δz, even where the grains thin out over less than a
// cell (the dilute top of the erodible case), where an arithmetic mean would make P negative.
#include <Eigen/Sparse>

#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gwflow/continuum/grid.hpp"
#include "gwflow/continuum/local_physics.hpp"
#include "gwflow/continuum/nonlinear.hpp"
#include "gwflow/continuum/scene.hpp"

namespace gwflow {

// The block unknowns a cell's rows use besides the states of the cells around it.
template <class T>
struct BlockVars {
  T log_p_lo, log_p_hi;  // ln P on the cell's lower and upper faces
  T log_theta;           // the cell's ln Θ
  T wall_slip, wall_log_theta;  // u_w, ln Θ_w at the bed
};

class SteadyProblem : public NonlinearProblem {
 public:
  SteadyProblem(const Scene& scene, Grid grid);

  void set_scene(const Scene& scene);  // same grid; the family member a continuation moves to
  // Another grid of the same cells over the scene's depth, which later depths scale from (the
  // front-following start's answer lies on a grid of its own); the scene is kept.
  void set_grid(Grid grid);
  const Scene& scene() const { return scene_; }
  const Grid& grid() const { return grid_; }
  const Terms& terms() const { return terms_; }

  int size() const override { return n_; }
  void residual(const Vector& x, Vector& r) const override;
  void jacobian(const Vector& x, Vector& r, SparseMatrix& J) const override;
  double step_limit(const Vector& x, const Vector& dx) const override;
  Vector pseudo_time_mass() const override;

  // Layout.
  int vars_per_cell() const { return nv_; }
  int index_log_pressure(int face) const { return face < cells_ ? face * nv_ : cells_ * nv_; }
  int index_us(int i) const { return i * nv_ + 1; }
  int index_uf(int i) const { return i * nv_ + 2; }
  int index_log_theta(int i) const { return i * nv_ + nv_ - 1; }
  int index_wall_slip() const { return cells_ * nv_ + 1; }
  int index_wall_log_theta() const { return cells_ * nv_ + 2; }

  // A cold start: the pressure of a uniform α0 column (a settled layer under an atmosphere where
  // α0 < α_min), a uniform Θ and a linear velocity. With `resolved_atmosphere` the atmosphere's
  // scale height is at least half the widest cell and its Θ the one that makes it so (a second
  // try of the cold path for dilute scenes; steady1d.cpp says why).
  Vector initial_guess(bool resolved_atmosphere = false) const;
  // Carry a solution to this problem's grid (for refinement studies and warm starts).
  // `extrapolate`: cell values beyond the other grid's first and last centres continue its end
  // slopes (else they take its end values).
  Vector interpolate_from(const SteadyProblem& other, const Vector& x_other, bool extrapolate = false) const;

  // Extra balance terms per cell, for manufactured-solution tests: {normal balance [Pa], solid and
  // fluid x-momentum [Pa], fluctuation energy [W/m²]}, each the cell integral of a source that
  // is subtracted from the cell's balance. Empty: none.
  void set_manufactured_sources(std::vector<std::array<double, 4>> sources) { sources_ = std::move(sources); }
  // The same for the rigid bed's two wall conditions: {shear stress [Pa], Θ flux [W/m²]} that the
  // Johnson–Jackson conditions (Eqs. 20–21) are to miss by.
  void set_manufactured_wall_sources(std::array<double, 2> s) { wall_sources_ = s; }

  // The balances of cell i (rows: normal, solid x, fluid x, Θ, and at i = 0 the two bed
  // conditions), each as the steady residual writes it: −(net flux + sources) over a scale. The
  // transient solver adds its storage and advection to these rows, so that its equilibria are
  // this problem's solutions to round-off.
  void cell_rows(int i, const BlockVars<double>& v, const CellState<double>* below, const CellState<double>& cell,
                 const CellState<double>* above, double out[6]) const;

  // The state of every cell (for output and diagnostics).
  std::vector<CellState<double>> cell_states(const Vector& x) const;

 private:
  template <class T>
  void cell_block(int i, const BlockVars<T>& v, const CellState<T>* below, const CellState<T>& cell,
                  const CellState<T>* above, T* out) const;
  template <bool Wet>
  void jacobian_impl(const Vector& x, Vector& r, SparseMatrix& J) const;

  Scene scene_;
  Grid grid_;
  Grid reference_grid_;  // the grid it was built with, which set_scene scales to a scene's depth
  Terms terms_;
  ClosureParams params_;
  int cells_, nv_, n_;
  std::vector<std::array<double, 4>> sources_;
  std::array<double, 2> wall_sources_{0.0, 0.0};
};

// Diagnostics of a solution, in the paper's terms.
struct SteadySummary {
  double mean_solid_fraction;        // Σ αs Δz / h
  double surface_solid_velocity;     // u_s of the top-most cell with αs ≥ 0.01 [m/s]
  double max_granular_temperature;   // [m²/s²]
  double granular_surface_height;    // h_s: where αs falls through 0.01 [m]
  double half_concentration_height;  // where αs falls through half its bed value [m]
  double flowing_layer_thickness;    // h_s − (lowest z where u_s ≥ 1% of its maximum) [m]
  double solid_discharge;            // ∫ αs u_s dz per unit width [m²/s]
  double fluid_discharge;            // ∫ αf u_f dz per unit width [m²/s]
  double bed_normal_stress;          // P_0 [Pa]
  double top_granular_pressure;      // P_N [Pa]
  double restitution_clip_fraction;  // share of the depth where Eq. 11 is clipped at 0
  int inverted_layers;               // dense layers lying on dilute ones (inverted_layers())
  bool jammed;                       // the grains only creep: surface u_s < 100 Ŝ_r h (the regularised
                                     // Coulomb law's creep), i.e. the column has no flowing state
};

SteadySummary summarize(const SteadyProblem& problem, const Vector& x);

// How many dense layers of a solid-fraction profile (bed upwards) lie on dilute ones: rises of αs
// by more than `contrast` above the lowest value below them since the last layer ended (by a fall
// of as much from its peak). 0 for a column whose αs falls to its surface; kinetic theory's deep
// wet columns form bands (stress-sweep case 2 solved 26 mm deep: 4 bands ~5 mm apart, at N = 100
// and 200 alike), and a dense lid on a hot dilute layer counts 1.
int inverted_layers(const std::vector<double>& solid_fraction, double contrast = 0.15);

// What a column from rest was doing where it stopped, from (t, mean u_s) samples in time order:
// over the last third of the run, "settled" (the range within 1 % of the mean), "accelerating"
// (the second half's mean above the first's by more than 0.3 of the range: a ramp gives 0.5, a
// swing about a steady mean ~0) or "unsettled"; "" when fewer than 4 samples fall there. With the
// window and the numbers the verdict rests on, for a message.
struct ColumnVerdict {
  std::string verdict;
  double window_start = NAN, window_end = NAN;  // [s]
  double lowest = NAN, highest = NAN, first = NAN, last = NAN;  // mean u_s in the window [m/s]
};
ColumnVerdict column_verdict(const std::vector<std::pair<double, double>>& mean_velocity_in_time);

// Whether a dry column can stand at rest on its slope: at rest Θ = 0, so the grains carry the
// weight by the frictional pressure alone, and the largest shear stress they can hold is
// p_s^f sin φ (Eq. 18 in simple shear: μs^f Ŝ = p_s^f sin φ) inside, p_s^f tan φ_w at a rigid bed
// (Eq. 20). In a uniform column τ/p_s = tan θ at every depth (the sidewall term, ∝ p_s, adds
// resistance that vanishes at the free surface, where the column yields first), so it stands iff
// tan θ ≤ sin φ, and tan θ ≤ tan φ_w on a rigid bed. A wet column has no such state in the model:
// the grains settle below a layer of clear water whose shear the bed's surface (p_s → 0) cannot
// hold. False for a wet scene and for a frictional model with no yield stress (Johnson–Jackson's
// is a viscosity). Sweeps use it to tell a scene below yield from a numerical failure.
bool dry_column_stands(const Scene& scene);

// Depth-integrated budgets of a solution, per unit bed area, each term from the same discrete
// operators the residual uses (for conservation checks and reports).
struct SteadyBudgets {
  double solid_gravity;        // Σ αs ρs g sinθ Δz [Pa]
  double fluid_gravity;        // Σ αf ρf g sinθ Δz [Pa]
  double drag_on_solid;        // Σ K (uf − us) Δz [Pa]
  double sidewall;             // Σ (2μw/W) p_s sign(us) Δz [Pa]
  double solid_bed_stress;     // τ_s at z = 0 [Pa]
  double fluid_bed_stress;     // αf μf duf/dz at z = 0 [Pa]
  double theta_production;     // Σ μs^c (dus/dz)² (faces) [W/m²]
  double theta_dissipation;    // Σ αs ρs J_s Δz [W/m²]
  double theta_fluid;          // Σ Γ Δz [W/m²]
  double theta_bed_flux;       // flux of fluctuation energy from the bed into the flow [W/m²]
  double solid_fraction_integral;  // Σ αs Δz [m]
  double pressure_drop;            // P_0 − P_N [Pa]
};
SteadyBudgets budgets(const SteadyProblem& problem, const Vector& x);

// The worst of the three budgets (solid and fluid x-momentum over the gravity drive, fluctuation
// energy over production + dissipation) as a fraction; closed means below kBudgetTolerance. The
// energy budget's denominator is floored at what the converged residual can leave unbalanced
// (numerics.tolerance × the Θ rows' scale ρs g √(g ds), over h) / kBudgetTolerance, so that
// "closed" reads: to 1e-6 relative, or to the solver's tolerance absolute. Without the floor a
// column whose Θ all but vanishes (a dry column creeping under a frictional viscosity, production
// ~1e-10 W/m²) was called unbalanced for the solver's round-off (measured: a rigid dry case of the
// stress sweep with the openfoam closures, 2e-4).
inline constexpr double kBudgetTolerance = 1e-6;
double budget_residual(const SteadyProblem& problem, const Vector& x);

struct SolveOptions {
  bool verbose = false;
  std::optional<Vector> initial;  // warm start on the same grid
  bool skip_unneeded_closures = true;  // warm start: no frictional closure where αs < α_min throughout
  // false: a warm start that does not converge ends the solve (its caller has a better path than
  // the cold one, e.g. a continuation from the flow it started from).
  bool cold_path = true;
  // The front-following start (numerics.front_following_start) may run: off in the solves the
  // coarse start and the front-following start make themselves, so that it runs once, last.
  bool front_following_start = true;
};

struct SolveReport {
  bool converged = false;
  int newton_iterations = 0;      // all Newton and corrector iterations
  int continuation_steps = 0;
  int folds = 0;
  double residual_norm = 0.0;
  double wall_seconds = 0.0;
  bool warm_start = false;
  bool frictional_skipped = false;  // warm start solved without Eqs. 18–19 (αs < α_min throughout; verified)
  bool viscous_start = false;       // cold path: the easy scene needed the 1000× viscous water
  bool resolved_atmosphere = false; // cold path: the easy scene needed the resolved atmosphere (initial_guess)
  bool transient_start = false;     // cold path: solved from where the transient column from rest settled
  double transient_time = NAN;      // … after this long simulated [s]
  bool depth_start = false;        // cold path: continued in depth from a column 20 ds deep
  bool homotopy_start = false;     // cold path: Newton's homotopy from where the transient column stopped
  bool resumed_column = false;     // cold path: the transient column, resumed where its steps ran out
  bool coarse_start = false;       // cold path: the scene solved on coarse_start_cells and carried here
  int coarse_start_cells = 0;
  // cold path: the water's viscosity reached from 100× it on a grid whose faces followed αs's
  // jumps (regridded this many times); the answer, and the problem, are on that grid.
  bool front_following_start = false;
  int regrids = 0;
  // … the path's start: "100× the water's viscosity", or "grains of 2650 kg/m³" (its second path)
  std::string front_following_from;
  // A failure whose coarse start found a steady state on a coarser grid and could not carry it
  // here: that flow and its cells (N/2, or N/4 where N/2 had no flow of its own and its coarse
  // start found one there); 0 / empty otherwise. Its depth-only spectrum (depth_stability) tells
  // whether the scene's flow, if it has one, is one a column would stay in.
  int uncarried_flow_cells = 0;
  Vector uncarried_flow;
  double path_parameter = NAN;  // cold path: λ ∈ [0, 2] where it stopped (2 = the scene itself)
  // When the transient start ran and no start converged: what its column from rest was doing
  // where it stopped, judged from its mean u_s over the last third of the run (column_verdict) —
  // "accelerating" (a rise larger than its swings), "unsettled" (swings above 1 % of it),
  // "settled" (it had settled, and Newton failed from there) — and the inverted layers of its last
  // state. "" / −1: not run.
  std::string transient_column;
  int transient_inverted_layers = -1;
  // When every start of the cold path failed: each start tried, in order, and why it failed, in
  // a clause short enough for a line of `gwflow solve`'s error (the whole account is `message`).
  struct FailedStart {
    std::string start;  // "the path from the easy scene", "the transient start", "the depth start", …
    std::string why;
  };
  std::vector<FailedStart> failed_starts;
  std::string message;
};

// Solve the scene on its grid. From a cold start: Newton (globalised by pseudo-transient
// continuation) on the easy member of the family (homotopy_scene at λ = 0), then pseudo-arclength
// continuation to the scene itself (λ = 2), the first part on coarser grids when
// numerics.grid_sequencing is on. From a warm start: Newton with a little pseudo time, falling
// back to the cold path if that fails.
SolveReport solve_steady(SteadyProblem& problem, Vector& x, const SolveOptions& options = {});

// The cold path's last start alone, which solve_steady runs where every other fails (a wet scene
// only): the scene at 100× the water's viscosity, then continued down to it on a grid whose faces
// follow αs's jumps, regridded every 20 steps (steady1d.cpp says how and why). On success
// `problem` is on that grid, of its cells (SolveReport::front_following_start, regrids).
SolveReport solve_on_following_grid(SteadyProblem& problem, Vector& x, const SolveOptions& options = {});

// The scene's steady problem on `cells` cells of the grid its numerics ask for (kind, bed
// refinement): the grid sequence's levels, the coarse start's grids and the grid check's.
std::unique_ptr<SteadyProblem> steady_problem_on(const Scene& scene, int cells);

// The steady state x of `coarse` carried to `fine`, the same scene on another grid, as the same
// branch's state there (no cold path: that could land on another of the scene's steady states).
// Newton from x interpolated first; where that fails (a sharp yield front does not survive
// interpolation), the yield regularisation is softened by continuation on `coarse`, the state
// interpolated and solved on `fine`, and sharpened back there by continuation. Where that fails
// too and pseudo_transient_iterations > 0 (the coarse start's last resorts), a wet scene's drag
// switch is widened to ±0.05 the same way, and last a pseudo-transient Newton (Δτ₀ = 0.1) of at
// most that many iterations runs from the interpolated state.
inline constexpr const char* kCarriedByNewton = "carried by Newton from the interpolated state";  // its message
SolveReport carry_to_grid(SteadyProblem& coarse, const Vector& x, SteadyProblem& fine, Vector& x_fine,
                          bool verbose = false, int pseudo_transient_iterations = 0);

// The family of scenes the cold path follows: λ = 0 easy, λ = 2 the target. `keep_yield`: the
// easy scene keeps the (smoothly regularised) Coulomb yield stress and the sidewall friction —
// the fallback for scenes whose easy member has no steady state without them (deep or steep
// columns accelerate). `viscous_start`: the easy scene's water is 1000× more viscous, and λ ∈ [0, 1]
// brings it to the target's — the fallback for wet scenes whose easy member has no guess near it.
Scene homotopy_scene(const Scene& target, double lambda, bool keep_yield = false, bool viscous_start = false);

}  // namespace gwflow
