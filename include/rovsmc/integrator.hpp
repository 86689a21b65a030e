// The sampled-data kernel's choice of fixed-step integrator for its state over a control
// period (sampled_controller.hpp):
//   rk4:   classical RK4 (rk4.hpp), four right-hand-side evaluations per sub-step;
//   euler: explicit Euler, x(t + h) = x + h f(t, x), one evaluation per sub-step.
// The controller's right-hand side switches (sgn in eqs. 36/62), so RK4 keeps no fourth order
// there; docs/kernel.md compares the two on tracking, chattering and cost.
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include "rovsmc/names.hpp"
#include "rovsmc/rk4.hpp"

namespace rovsmc {

/// Fixed-step method of the kernel's sub-steps.
enum class Integrator {
  rk4,    ///< classical fourth-order Runge-Kutta (the default)
  euler,  ///< explicit (forward) Euler
};

/// The methods' names (scenario key `sampling.integrator`, the C API's `integrator`).
inline constexpr std::array<Named<Integrator>, 2> kIntegrators{{
    {"rk4", Integrator::rk4},
    {"euler", Integrator::euler},
}};

/// The method's name.
constexpr const auto& names_table(Integrator) {
  return kIntegrators;
}

constexpr const char* name(Integrator integrator) {
  return name_of(kIntegrators, integrator);
}

/// The method called `text`, or nothing.
constexpr std::optional<Integrator> integrator_named(std::string_view text) {
  return value_named(kIntegrators, text);
}

/// One explicit Euler step of dx/dt = f(t, x): x += h f(t, x). `rate` receives f(t, x).
template <class State, class Rhs>
[[gnu::always_inline]] inline void euler_step(Rhs&& f, double t, double h, State& x, State& rate) {
  f(t, x, rate);
  x += h * rate;
}

}  // namespace rovsmc
