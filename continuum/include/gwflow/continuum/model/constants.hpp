#pragma once
// Physical constants and unit conversions in one place: angles are in radians past the file
// boundary, in degrees only in case files and outputs.
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace gwflow {

inline constexpr double kStandardGravity = 9.81;  // g [m/s²], the paper's value
inline constexpr double kPi = M_PI;

inline double degrees_to_radians(double degrees) { return degrees * kPi / 180.0; }
inline double radians_to_degrees(double radians) { return radians * 180.0 / kPi; }

// The angle in degrees to report for `radians`: the decimal with the fewest significant digits
// whose conversion gives back `radians` exactly — so that 22° read from a case file is reported as
// 22, not 21.999999999999996, and the reported value reads back to the same radians.
inline double degrees_of(double radians) {
  const double d = radians_to_degrees(radians);
  for (int digits = 1; digits <= 17; ++digits) {
    char text[40];
    std::snprintf(text, sizeof text, "%.*g", digits, d);
    const double t = std::strtod(text, nullptr);
    if (degrees_to_radians(t) == radians) return t;
  }
  for (const double t : {std::nextafter(d, -INFINITY), std::nextafter(d, INFINITY)})
    if (degrees_to_radians(t) == radians) return t;
  return d;  // none converts back exactly: the nearest
}

}  // namespace gwflow
