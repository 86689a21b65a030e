// The sampled-data kernel's choice of fixed-step integrator for its state over a control
// period (sampled_controller.hpp):
//   rk4:   classical RK4 (rk4.hpp), four right-hand-side evaluations per sub-step;
//   euler: explicit Euler, x(t + h) = x + h f(t, x), one evaluation per sub-step.
// The controller's right-hand side switches (sgn in eqs. 36/62), so RK4 keeps no fourth order
// there; docs/kernel.md compares the two on tracking, chattering and cost.
#pragma once

#include <optional>
#include <string_view>

#include "rovsmc/rk4.hpp"

namespace rovsmc {

/// Fixed-step method of the kernel's sub-steps.
enum class Integrator {
  rk4,    ///< classical fourth-order Runge-Kutta (the default)
  euler,  ///< explicit (forward) Euler
};

/// "rk4" or "euler".
constexpr const char* name(Integrator integrator) {
  return integrator == Integrator::euler ? "euler" : "rk4";
}

/// The method called `text` ("rk4", "euler"), or nothing.
constexpr std::optional<Integrator> integrator_named(std::string_view text) {
  if (text == "rk4") return Integrator::rk4;
  if (text == "euler") return Integrator::euler;
  return std::nullopt;
}

/// The allowed names, for messages.
inline constexpr const char* kIntegratorNames = "rk4, euler";

/// One explicit Euler step of dx/dt = f(t, x): x += h f(t, x). `rate` receives f(t, x).
template <class State, class Rhs>
[[gnu::always_inline]] inline void euler_step(Rhs&& f, double t, double h, State& x, State& rate) {
  f(t, x, rate);
  x += h * rate;
}

}  // namespace rovsmc
