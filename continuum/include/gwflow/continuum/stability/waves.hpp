#pragma once
// Downslope waves on the steady uniform flow in the full model (issue 3's roll-wave question
// without the depth-averaged reduction of long_wave.hpp): the transient column's equations with
// their x-derivatives restored (the paper's Eqs. 1–4 and 12 in (x, z)), linearised about the
// steady state and Fourier-transformed in x, δ(·) ∝ e^{ikx + λt}, with a free surface. Each k gives
// a generalised eigenproblem (J(k) + λ M(k)) v = 0 on the depth grid; k = 0 is the depth-only
// problem of stability.hpp plus the neutral modes of the column's two conserved volumes.
//
// What k adds to the depth-only operator (which is taken as it is, ∂F/∂y of the transient column):
//   - continuity: ∂(αs u_s)/∂x in each phase; the mixture's normal volume flux j = αs w_s + αf w_f
//     is no longer 0 but −ik ∫₀^z (δ(αs u_s) + δ(αf u_f)) dz' (impermeable bed), so the fluid's
//     normal velocity is w_f = (j − αs w_s)/αf;
//   - x-momentum: advection ∂(α ρ u u)/∂x, the fluid-pressure gradient −α ik δp_f, the granular
//     pressure gradient −ik δp_s (with closures.granular_pressure_gradient = alpha_only, only
//     (∂p_s/∂αs)|_Θ ik δαs, as in the depth-only rows), ∂τ_xx/∂x and the ∂w/∂x part of τ_xz
//     (Eqs. 8, 15, 17 with the viscosity of the depth-only rows). δp_f follows from the fluid's
//     normal momentum, integrated down from the surface, where p_f = 0 on the moved surface:
//     δp_f(h) = ρf g cosθ η;
//   - normal momentum (the grains', with δp_f eliminated as in the transient column): advection,
//     ∂τ_zx/∂x, the ∂u/∂x part of τ_zz, and the inertia and drag of j;
//   - Θ (Eq. 12): advection, conduction along x, the ∂w/∂x part of the shear production and the
//     compression work −p_s^c ∂u/∂x.
// The surface z = h + η: the water moves it (∂η/∂t + u_f ∂η/∂x = w_f at h) and the grains do not
// cross it (w_s = ∂η/∂t + u_s ∂η/∂x), as at the steady problem's lid, where the granular normal
// stress is what holds them; p_f = 0 on it. Shear stress and Θ flux vanish on the moved surface, so
// at z = h they are −η times their base gradient (over the top cell). The bed stays as in the
// depth-only rows (w = 0; its slip and Θ conditions have no x-derivative).
// Under a lid (WaveTop::lid, the (x, z) box's top: plane2d/problem.hpp) the surface does not move
// (η = 0): the grains do not cross it (w_s = 0 at h), the mixture's normal flux vanishes there
// (j(h) = 0, i.e. the discharge's perturbation ∫ δq dz = 0 for k > 0), and the fluid pressure at
// h is the lid's, an unknown of its own (its Lagrange multiplier) where η's slot was.
// The box has every x-term of the analysis, so the lid's analysis is the Δx → 0 limit of the box's
// own linear waves (plane2d/linear_waves.hpp). WaveTerms drops groups of x-terms, to see what each
// does to the waves (without the non-hydrostatic part δp_f is the surface's at every height).
// Wet scenes only: a dry column's top is the steady problem's lid over a dilute atmosphere of
// grains, with no free surface of its own in the model (a surface carrying the lid's load made the
// k = 0 spectrum of Table 1's dry rigid column grow at 1.39 1/s where the lid's decays at −0.11 1/s;
// which of the two is the model's answer is open, so neither is offered).
// Left out, as in the transient column: the fluid's normal deviatoric stress, the sidewall friction
// on w_s, and the dependence of Eq. 18's μs^f on ∇·U in the shear stress.
#include <Eigen/Core>

#include <complex>
#include <string>
#include <vector>

#include "gwflow/continuum/transient/column.hpp"
#include "gwflow/continuum/stability/verdict.hpp"

namespace gwflow {

enum class WaveTop { free_surface, lid };
// The x-terms the analysis keeps, by group (all of them: the full model; fewer to see what each
// group does to the waves, as docs/plane2d.md's "Linear waves of the box" reports).
struct WaveTerms {
  bool normal_stress_x = true;   // ∂τ_xx/∂x in the x-momenta, the ∂u/∂x part of τ_zz in the normal one
  bool shear_stress_x = true;    // the ∂w/∂x part of τ_xz and of the production, ∂τ_zx/∂x in the normal momentum
  bool conduction_x = true;      // Θ's conduction along x
  bool normal_advection = true;  // u ∂w/∂x in the normal momentum (both phases)
  bool nonhydrostatic = true;    // the non-hydrostatic part of δp_f (its x-gradient)
  static WaveTerms full() { return {}; }
};
struct WaveOptions {
  WaveTop top = WaveTop::free_surface;
  WaveTerms terms = WaveTerms::full();
};

// The linearised operator at one wavenumber, in the transient column's unknowns followed by the
// grain volume below the surface, the grains' normal velocity at the surface (substituted: an
// algebraic slot) and η (under a lid: the lid's pressure over ρs g h, algebraic). Throws
// std::invalid_argument on a dry scene or a k < 0.
struct WaveOperator {
  double wavenumber = 0.0;   // k [1/m]
  Eigen::MatrixXcd J, M;     // (J + λ M) v = 0
  std::vector<int> algebraic;  // unknowns with no rate (the bed's u_w and ln Θ_w; wet: w_s at the surface)
  int index_top_volume = 0, index_top_velocity = 0, index_surface = 0;  // index_surface: η, or the lid's pressure
  WaveTop top = WaveTop::free_surface;
  // An index-2 multiplier (the lid's pressure at k > 0), -1 where there is none: an algebraic
  // unknown absent from its own row, a constraint on the others (wave_spectrum reduces it).
  int multiplier = -1;
  // w_s at the surface as a linear form on the unknowns (wet: substituted, its slot is 0 in a mode).
  Eigen::RowVectorXcd top_velocity;
};

// `equilibrium`: the transient column's equilibrium (StabilityResult::equilibrium, polished).
WaveOperator wave_operator(const TransientProblem& problem, const Vector& equilibrium, double wavenumber,
                           const WaveOptions& options = {}, double jacobian_step = 1e-7);

struct WaveSpectrum {
  double wavenumber = 0.0;                          // [1/m]
  std::vector<std::complex<double>> eigenvalues;    // λ [1/s], largest real part first
  int unstable = 0;                                 // Re λ > kSpectrumRoundOff n |λ|max
  double largest_rate = 0.0;                        // |λ|max [1/s]
  // The mode with the largest Re λ: its eigenvector in wave_operator's unknowns and the phase
  // speed −Im λ / k [m/s] (downslope positive).
  Eigen::VectorXcd leading_vector;
  double leading_phase_speed = NAN;
};
// The finite eigenvalues of the operator: the algebraic unknowns are eliminated (Schur complement),
// and the rest, −M⁻¹ J, balanced by powers of 2, goes to Eigen's complex Schur decomposition.
WaveSpectrum wave_spectrum(const WaveOperator& op, bool leading_vector = false);

struct WaveDispersion {
  std::vector<WaveSpectrum> spectra;  // one per wavenumber
  int unstable_wavenumbers = 0;
  double max_growth_rate = -INFINITY;  // over the wavenumbers [1/s]
  double most_unstable_wavenumber = NAN;
  double equilibrium_residual = NAN;   // of the polished equilibrium
  Vector equilibrium;                  // the polished equilibrium (wave_operator's base state)
  double wall_seconds = 0.0;
  StabilityVerdict verdict() const { return unstable_wavenumbers > 0 ? StabilityVerdict::unstable : StabilityVerdict::stable; }
};
// The spectra at `wavenumbers` [1/m] about the transient column's equilibrium (polished as in
// linear_stability), the wavenumbers shared among the machine's cores.
WaveDispersion wave_dispersion(const TransientProblem& problem, const Vector& equilibrium,
                               const std::vector<double>& wavenumbers, const WaveOptions& options = {});
// `count` wavenumbers [1/m], kh log-spaced from 1e-3 up to 1e2 or to a wavelength of
// kShortestWaveDiameters grain diameters, whichever is longer: a continuum's equations say nothing
// of waves a few grains long, and the depth grid's cells are near that size.
constexpr double kShortestWaveDiameters = 10.0;
std::vector<double> default_wavenumbers(double depth, double grain_diameter, int count = 16);

// A mode's fields at the cell centres (δαs, δu_s, δu_f, δ ln Θ, δw_s), each scaled to max |·| = 1,
// real and imaginary parts; `surface_share` = |η| / (max |δαs| h), how far the mode moves the
// surface against how far it moves the grains (0 under a lid).
Profiles wave_mode_profiles(const TransientProblem& problem, const WaveOperator& op, const Eigen::VectorXcd& v,
                            double& surface_share);

}  // namespace gwflow
