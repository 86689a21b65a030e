// The ocean current: an earth-fixed (NED) water velocity V_c(t) the plant moves in (Fossen
// 2021, Section 10.3). A constant part, `speed` towards `direction` plus a vertical rate, and an
// optional first-order Gauss-Markov part per earth axis:
//
//   V_c(t) = (U cos(beta), U sin(beta), w_c) + x(t)           [m/s], beta from north to east
//   x_i: dx/dt = -x/T + white noise, stationary std sigma      (per axis i = x, y, z)
//
// x is drawn by its exact discretization on a knot grid t_k = k Delta,
//
//   x_{k+1} = a x_k + sigma sqrt(1 - a^2) n_k,   a = exp(-Delta / T),   x_0 = sigma n_0,
//
// n_k ~ N(0, 1) a pure function of (seed, k, axis) (random.hpp, as the sensor noise), so the
// process is stationary from t = 0 and the same on every machine. Each knot's value is clamped
// to [-limit, limit] (the recursion itself runs unclamped, so the clamp does not bias it).
// Between knots V_c is interpolated linearly and V_c_dot is the segment's slope. The knots
// reach one past the horizon (the run's duration), so up to it the numbers do not depend on
// the horizon (a 5-s run reads the first 5 s of a 50-s run's current, bit for bit); after the
// last knot V_c is held (V_c_dot = 0). Every knot is drawn at construction:
// value() and rate() allocate nothing and throw nothing.
//
// The controller's nominal model knows nothing of the current: it is a disturbance to it.
#pragma once

#include <cstdint>
#include <vector>

#include "rovsmc/types.hpp"

namespace rovsmc {

/// The Gauss-Markov part of one earth axis. std = 0 (the default): none.
struct GaussMarkovAxis {
  double time_constant = 60.0;  ///< T [s], > 0
  double std = 0.0;             ///< sigma, the stationary standard deviation [m/s], >= 0
  std::uint64_t seed = 1;       ///< of the axis's noise
  double limit = 1.0;           ///< |x_i| clamp [m/s], > 0
};

/// The Gauss-Markov part on the earth axes x (north), y (east), z (down).
struct GaussMarkovParameters {
  GaussMarkovAxis x{60.0, 0.0, 1, 1.0};
  GaussMarkovAxis y{60.0, 0.0, 2, 1.0};
  GaussMarkovAxis z{60.0, 0.0, 3, 1.0};
  double sample_period = 0.1;  ///< Delta, the knot spacing [s], > 0

  bool enabled() const { return x.std > 0.0 || y.std > 0.0 || z.std > 0.0; }
};

/// The current of a scenario's `current:` block. The defaults: no current.
struct CurrentParameters {
  double speed = 0.0;      ///< U, horizontal speed of the constant part [m/s], >= 0
  double direction = 0.0;  ///< beta, where it flows TO, from north towards east [rad]
  double vertical = 0.0;   ///< w_c, the constant part's down component [m/s]
  GaussMarkovParameters gauss_markov;
  /// The knots cover [0, horizon + Delta] [s]; not a scenario key: Scenario::loop_for sets it to
  /// simulation.duration. After it the current is held.
  double horizon = 0.0;

  /// False: no current; the plant runs the equations without it (the paper's, bit for bit).
  bool enabled() const { return speed != 0.0 || vertical != 0.0 || gauss_markov.enabled(); }
};

/// The earth-fixed current and its rate at one instant.
struct CurrentSample {
  Vec3 velocity = Vec3::Zero();  ///< V_c [m/s], NED
  Vec3 rate = Vec3::Zero();      ///< dV_c/dt [m/s^2]
};

/// V_c(t) of CurrentParameters. Immutable after construction; thread-safe to share.
class OceanCurrent {
 public:
  /// Draws the knots (ceil(horizon / Delta) + 2 per axis). Throws std::invalid_argument naming
  /// the field when a value is out of its range (the scenario's reader checks first).
  explicit OceanCurrent(const CurrentParameters& parameters = {});

  const CurrentParameters& parameters() const { return parameters_; }
  bool enabled() const { return enabled_; }
  /// The constant part (U cos(beta), U sin(beta), w_c) [m/s].
  const Vec3& constant() const { return constant_; }

  /// V_c(t) and its rate. Real-time safe.
  CurrentSample at(double t) const noexcept;

  /// The Gauss-Markov knots x_k (clamped), k = 0 .. knot_count() - 1 [m/s]; for tests.
  const std::vector<Vec3>& knots() const { return knots_; }

 private:
  CurrentParameters parameters_;
  bool enabled_ = false;
  Vec3 constant_ = Vec3::Zero();
  double knot_rate_ = 0.0;  // 1 / Delta [1/s]
  std::vector<Vec3> knots_;
};

}  // namespace rovsmc
