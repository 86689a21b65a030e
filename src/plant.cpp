#include "rovsmc/plant.hpp"

#include <cmath>

#include "rovsmc/rk4.hpp"
#include "rovsmc/time_grid.hpp"

namespace rovsmc {

Plant::Plant(const ClosedLoopParameters& loop, const InitialConditions& initial, double step)
    : loop_(loop), initial_(initial), grid_(step), signals_(loop_, step) {
  reset();
}

void Plant::reset() {
  x_ = ClosedLoopState{};
  x_.eta() = initial_.eta;
  x_.nu() = initial_.nu;
  command_.setZero();
  k_ = 0;
}

void Plant::step(const ThrustVector& command) {
  command_ = loop_.thrusters().clamp(command);
  command_.tail(kMaxThrusters - loop_.thrusters().count()).setZero();
  // As simulate()'s loop between the samples of a sampled controller (simulation.cpp's
  // ZeroOrderHoldKernel): the same time signals per RK4 stage, the same right-hand side.
  signals_.advance_to(k_);
  int stage = 0;
  const auto rhs = [&](double, const ClosedLoopState& state, ClosedLoopState& rate) {
    loop_.plant_derivative(signals_.of_stage(stage), state, command_, rate);
    ++stage;
  };
  rk4_step(rhs, grid_.time(k_), grid_.step(), x_, k1_, k2_, k3_, k4_, scratch_);
  ++k_;
}

std::optional<std::int64_t> Plant::steps_in(double dt) const {
  const double n = dt / grid_.step();
  const double whole = std::round(n);
  // (Beyond 2^53 steps the count is not exact.)
  if (!(whole >= 1.0 && whole <= 0x1p53) || !whole_steps(n)) return std::nullopt;
  return static_cast<std::int64_t>(whole);
}

}  // namespace rovsmc
