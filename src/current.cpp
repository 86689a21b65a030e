#include "rovsmc/current.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "current_knots.hpp"
#include "number_text.hpp"
#include "rovsmc/random.hpp"

namespace rovsmc {

namespace {

// The counter key of axis i's noise: apart from the sensor's (its DOF, 0..3), so that a sensor
// and a current given the same seed draw independent numbers.
constexpr std::uint64_t kCurrentKey = 16;

void require(bool ok, const std::string& field, double value, const char* allowed) {
  if (!ok) {
    throw std::invalid_argument("current." + field + " = " + detail::shortest_text(value) +
                                " is out of range (allowed: " + allowed + ")");
  }
}

}  // namespace

OceanCurrent::OceanCurrent(const CurrentParameters& p) : parameters_(p), enabled_(p.enabled()) {
  require(std::isfinite(p.speed) && p.speed >= 0.0, "speed", p.speed, "speed >= 0 [m/s]");
  require(std::isfinite(p.direction), "direction", p.direction, "a finite angle [rad]");
  require(std::isfinite(p.vertical), "vertical", p.vertical, "a finite number [m/s]");
  require(std::isfinite(p.horizon) && p.horizon >= 0.0, "horizon", p.horizon, "horizon >= 0 [s]");
  const GaussMarkovParameters& g = p.gauss_markov;
  constant_ = Vec3(p.speed * std::cos(p.direction), p.speed * std::sin(p.direction), p.vertical);
  if (!g.enabled()) return;

  const std::array<const GaussMarkovAxis*, 3> axes = {&g.x, &g.y, &g.z};
  const std::array<const char*, 3> names = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const GaussMarkovAxis& a = *axes[static_cast<std::size_t>(i)];
    const std::string prefix = std::string("gauss_markov.") + names[static_cast<std::size_t>(i)];
    require(std::isfinite(a.time_constant) && a.time_constant > 0.0, prefix + ".time_constant",
            a.time_constant, "time_constant > 0 [s]");
    require(std::isfinite(a.std) && a.std >= 0.0, prefix + ".std", a.std, "std >= 0 [m/s]");
    require(std::isfinite(a.limit) && a.limit > 0.0, prefix + ".limit", a.limit, "limit > 0 [m/s]");
  }
  require(std::isfinite(g.sample_period) && g.sample_period > 0.0, "gauss_markov.sample_period",
          g.sample_period, "sample_period > 0 [s]");
  // One knot past the horizon: every instant of the run (its last RK4 stage at t = horizon
  // included) lies inside a segment, so a longer horizon gives the same numbers up to it.
  const double knots = detail::current_knots(p.horizon, g.sample_period);
  require(knots <= detail::kMaxCurrentKnots, "gauss_markov.sample_period", g.sample_period,
          "horizon / sample_period + 2 <= 1e7 knots (a longer sample_period)");

  knot_rate_ = 1.0 / g.sample_period;
  knots_.assign(static_cast<std::size_t>(knots), Vec3::Zero());
  for (int i = 0; i < 3; ++i) {
    const GaussMarkovAxis& a = *axes[static_cast<std::size_t>(i)];
    if (a.std == 0.0) continue;
    const auto key = kCurrentKey + static_cast<std::uint64_t>(i);
    const double decay = std::exp(-g.sample_period / a.time_constant);  // a
    const double drive = a.std * std::sqrt(1.0 - decay * decay);        // sigma sqrt(1 - a^2)
    double state = a.std * counter_normal(a.seed, 0, key, 0);           // stationary x_0
    for (std::size_t k = 0; k < knots_.size(); ++k) {
      if (k > 0) state = decay * state + drive * counter_normal(a.seed, k, key, 0);
      knots_[k][i] = std::clamp(state, -a.limit, a.limit);
    }
  }
}

CurrentSample OceanCurrent::at(double t) const noexcept {
  CurrentSample out;
  out.velocity = constant_;
  if (knots_.empty()) return out;
  const double position = std::max(0.0, t) * knot_rate_;  // t / Delta
  const double last = static_cast<double>(knots_.size() - 1);
  if (!(position < last)) {  // after the last knot (or NaN): held
    out.velocity += knots_.back();
    return out;
  }
  const double segment = std::floor(position);
  const auto k = static_cast<std::size_t>(segment);
  const Vec3 step = knots_[k + 1] - knots_[k];
  out.velocity += knots_[k] + (position - segment) * step;
  out.rate = step * knot_rate_;
  return out;
}

}  // namespace rovsmc
