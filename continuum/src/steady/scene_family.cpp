// The family of scenes the cold path follows (homotopy_scene, steady/solve.hpp).
#include <algorithm>
#include <cmath>

#include "steady/cold_path.hpp"

namespace gwflow {

Scene homotopy_scene(const Scene& target, double lambda, bool keep_yield, bool viscous_start) {
  // λ ∈ [0, 1]: the physics moves from the easy scene (constant e = e_d, blended drag, no
  // sidewall, no Coulomb yield stress) to the target, with a smooth yield regularisation;
  // λ ∈ [1, 2]: the regularisation sharpens to the target's (docs/model.md: large to small). Moving
  // the yield front with a sharp regularisation costs a step per cell it crosses; sharpening a
  // front already in place does not.
  constexpr double kEasyRegularisationFactor = 1e3;
  const double w = std::clamp(lambda, 0.0, 1.0);
  const double sharpening = std::clamp(lambda - 1.0, 0.0, 1.0);
  Scene s = target;
  s.homotopy.restitution_weight = w;
  s.homotopy.drag_weight = w;
  s.homotopy.yield_weight = keep_yield ? 1.0 : w;
  if (target.has_sidewall() && !keep_yield) s.channel_width = w > 0 ? target.channel_width / w : INFINITY;
  s.numerics.strain_rate_regularisation =
      target.numerics.strain_rate_regularisation * std::pow(kEasyRegularisationFactor, 1.0 - sharpening);
  // The drag switch is smoothed on the physics half (cold_path::kEasyDragSwitchWidth) and sharpened to the
  // target's width with the yield regularisation.
  const double target_width = target.numerics.drag_switch_width;
  s.numerics.drag_switch_width = target_width + (std::max(cold_path::kEasyDragSwitchWidth, target_width) - target_width) * (1.0 - sharpening);
  // A clear layer of laminar water over settled grains runs at g sinθ h_w²/(2ν): km/s for a few
  // cm at 10–30° (the model has no turbulence). No initial guess is near that; water 1000× more
  // viscous runs at m/s, and the physics half of the path brings the viscosity down geometrically.
  constexpr double kEasyViscosityFactor = 1e3;
  if (viscous_start && target.has_fluid())
    s.fluid_properties.viscosity = target.fluid_properties.viscosity * std::pow(kEasyViscosityFactor, 1.0 - w);
  return s;
}

}  // namespace gwflow
