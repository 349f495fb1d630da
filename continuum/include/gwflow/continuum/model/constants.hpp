#pragma once
// Physical constants and unit conversions in one place (DESIGN.md, "Habits").
#include <cmath>

namespace gwflow {

inline constexpr double kStandardGravity = 9.81;  // g [m/s²], the paper's value
inline constexpr double kPi = M_PI;

inline double degrees_to_radians(double degrees) { return degrees * kPi / 180.0; }
inline double radians_to_degrees(double radians) { return radians * 180.0 / kPi; }

}  // namespace gwflow
