// Classical fixed-step fourth-order Runge-Kutta:
//   k1 = f(t, x), k2 = f(t + h/2, x + h/2 k1), k3 = f(t + h/2, x + h/2 k2), k4 = f(t + h, x + h k3)
//   x(t + h) = x + h/6 (k1 + 2 k2 + 2 k3 + k4)
#pragma once

namespace rovsmc {

/// One RK4 step of dx/dt = f(t, x). `f(t, x, dx)` writes dx; `State` supports +, scalar *.
/// Also hands back k1 = f(t, x) so that outputs at the start of the step need no extra call.
template <class State, class Rhs>
[[gnu::always_inline]] inline void rk4_step(Rhs&& f, double t, double h, State& x, State& k1,
                                            State& k2, State& k3, State& k4, State& scratch) {
  const double half = 0.5 * h;
  f(t, x, k1);
  scratch = x + half * k1;
  f(t + half, scratch, k2);
  scratch = x + half * k2;
  f(t + half, scratch, k3);
  scratch = x + h * k3;
  f(t + h, scratch, k4);
  x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace rovsmc
