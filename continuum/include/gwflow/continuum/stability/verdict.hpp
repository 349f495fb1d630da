#pragma once
// What a linear-stability computation says of a steady flow, one word each: `stable` (no mode
// grows), `unstable` (a mode grows), and, where a computation cannot say, `unresolved` (the depth
// spectrum's two difference steps disagree: docs/stability.md), `ill_posed` (the long-wave
// reduction's characteristic speeds are complex) or `error` (it did not complete; its message says
// why). to_string gives the word the CSV and JSON outputs carry.
#include <optional>
#include <ostream>
#include <string>

namespace gwflow {

enum class StabilityVerdict { stable, unstable, unresolved, ill_posed, error };

inline const char* to_string(StabilityVerdict v) {
  switch (v) {
    case StabilityVerdict::stable: return "stable";
    case StabilityVerdict::unstable: return "unstable";
    case StabilityVerdict::unresolved: return "unresolved";
    case StabilityVerdict::ill_posed: return "ill-posed";
    case StabilityVerdict::error: return "error";
  }
  return "error";
}

// "" where no verdict was computed.
inline std::string to_string(const std::optional<StabilityVerdict>& v) { return v ? to_string(*v) : ""; }

inline std::ostream& operator<<(std::ostream& os, StabilityVerdict v) { return os << to_string(v); }

}  // namespace gwflow
