// Classical fixed-step fourth-order Runge-Kutta:
//   k1 = f(t, x), k2 = f(t + h/2, x + h/2 k1), k3 = f(t + h/2, x + h/2 k2), k4 = f(t + h, x + h k3)
//   x(t + h) = x + h/6 (k1 + 2 k2 + 2 k3 + k4)
#pragma once

namespace rovsmc {

/// How rk4_step runs its four stages: as a loop (the right-hand side inlined once: the closed
/// loop's, which is large) or unrolled (four straight-line copies: a small right-hand side, the
/// sampled kernel's sub-step, then keeps the state and its constants in registers). The same
/// operations in the same order either way, so the same bits.
enum class Rk4Stages { loop, unrolled };

/// One RK4 step of dx/dt = f(t, x) from `x` at t into `next` at t + h. `next` may be `x` (the
/// step in place, below) or another state, which leaves `x` as it was (the simulation loop
/// keeps the state at t so, without a copy). `f(t, x, dx)` writes dx; `State` supports +,
/// scalar * (component-wise, so the last line may write into `x` itself). Also hands back
/// k1 = f(t, x) so that outputs at the start of the step need no extra call.
template <Rk4Stages Stages = Rk4Stages::loop, class State, class Rhs>
[[gnu::always_inline]] inline void rk4_step(Rhs&& f, double t, double h, const State& x,
                                            State& next, State& k1, State& k2, State& k3, State& k4,
                                            State& scratch) {
  const double half = 0.5 * h;
  State* const k[4] = {&k1, &k2, &k3, &k4};
  const double advance[4] = {half, half, h, 0.0};
  if constexpr (Stages == Rk4Stages::unrolled) {
#pragma GCC unroll 4
    for (int stage = 0; stage < 4; ++stage) {
      f(t + (stage == 0 ? 0.0 : advance[stage - 1]), stage == 0 ? x : scratch, *k[stage]);
      if (stage < 3) scratch = x + advance[stage] * *k[stage];
    }
  } else {
    for (int stage = 0; stage < 4; ++stage) {
      f(t + (stage == 0 ? 0.0 : advance[stage - 1]), stage == 0 ? x : scratch, *k[stage]);
      if (stage < 3) scratch = x + advance[stage] * *k[stage];
    }
  }
  next = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// The step in place: `x` at t becomes the state at t + h.
template <Rk4Stages Stages = Rk4Stages::loop, class State, class Rhs>
[[gnu::always_inline]] inline void rk4_step(Rhs&& f, double t, double h, State& x, State& k1,
                                            State& k2, State& k3, State& k4, State& scratch) {
  rk4_step<Stages>(f, t, h, x, x, k1, k2, k3, k4, scratch);
}

}  // namespace rovsmc
