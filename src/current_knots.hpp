// The size of the ocean current's knot table (current.hpp), internal (not installed): one rule
// for OceanCurrent and the scenario reader, which refuses a scenario past it before the run.
#pragma once

#include <cmath>

namespace rovsmc::detail {

/// Most knots per axis: 10^7 (240 MB for the three axes), a run of 10^6 s at 0.1 s.
inline constexpr double kMaxCurrentKnots = 1e7;

/// The knots of a run of `horizon` [s] at `sample_period` [s]: ceil(horizon / Delta) + 1
/// intervals, one past the horizon (see current.hpp).
inline double current_knots(double horizon, double sample_period) {
  return std::ceil(horizon / sample_period) + 2.0;
}

}  // namespace rovsmc::detail
