// The classical fourth-order Runge-Kutta step: fourth-order global convergence on ODEs with
// known solutions, and the stage times t, t + h/2, t + h/2, t + h.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "rovsmc/rk4.hpp"

namespace rovsmc {
namespace {

using State = Eigen::Vector2d;

// Integrates from t = 0 to t = 1 with n steps.
template <class Rhs>
State integrate(Rhs&& f, State x, int n) {
  const double h = 1.0 / n;
  State k1, k2, k3, k4, scratch;
  for (int k = 0; k < n; ++k) rk4_step(f, k * h, h, x, k1, k2, k3, k4, scratch);
  return x;
}

// Observed order from the errors at h, h/2, h/4.
void expect_fourth_order(const double e1, const double e2, const double e3) {
  ASSERT_GT(e3, 1e-13) << "errors too small to measure the order";
  const double ratio12 = e1 / e2;
  const double ratio23 = e2 / e3;
  const double order12 = std::log2(ratio12);
  const double order23 = std::log2(ratio23);
  EXPECT_NEAR(ratio12, 16.0, 2.5) << "errors " << e1 << " " << e2;
  EXPECT_NEAR(ratio23, 16.0, 2.5) << "errors " << e2 << " " << e3;
  EXPECT_GE(order12, 3.8);
  EXPECT_LE(order12, 4.2);
  EXPECT_GE(order23, 3.8);
  EXPECT_LE(order23, 4.2);
}

// x' = -x + sin t (time-dependent), x(0) = x0: x = (x0 + 1/2) e^-t + (sin t - cos t) / 2.
// Second component: y' = -2 y, y(0) = 1: y = e^-2t.
TEST(Rk4, FourthOrderConvergenceOnForcedLinearOde) {
  const auto f = [](double t, const State& x, State& dx) {
    dx[0] = -x[0] + std::sin(t);
    dx[1] = -2.0 * x[1];
  };
  const State x0(0.7, 1.0);
  const double exact0 = (0.7 + 0.5) * std::exp(-1.0) + (std::sin(1.0) - std::cos(1.0)) / 2.0;
  const double exact1 = std::exp(-2.0);
  double errors[3][2];
  const int steps[3] = {10, 20, 40};
  for (int i = 0; i < 3; ++i) {
    const State x = integrate(f, x0, steps[i]);
    errors[i][0] = std::abs(x[0] - exact0);
    errors[i][1] = std::abs(x[1] - exact1);
  }
  expect_fourth_order(errors[0][0], errors[1][0], errors[2][0]);
  expect_fourth_order(errors[0][1], errors[1][1], errors[2][1]);
}

// x'' = -x: x = cos t, x' = -sin t from (1, 0).
TEST(Rk4, FourthOrderConvergenceOnHarmonicOscillator) {
  const auto f = [](double, const State& x, State& dx) {
    dx[0] = x[1];
    dx[1] = -x[0];
  };
  const State exact(std::cos(1.0), -std::sin(1.0));
  double e[3];
  const int steps[3] = {8, 16, 32};
  for (int i = 0; i < 3; ++i) e[i] = (integrate(f, State(1.0, 0.0), steps[i]) - exact).norm();
  expect_fourth_order(e[0], e[1], e[2]);
}

TEST(Rk4, StagesAreEvaluatedAtTheClassicalTimes) {
  std::vector<double> times;
  std::vector<State> states;
  const auto f = [&](double t, const State& x, State& dx) {
    times.push_back(t);
    states.push_back(x);
    dx = State(1.0, 2.0);
  };
  State x(1.0, -1.0);
  State k1, k2, k3, k4, scratch;
  const double t = 0.3, h = 0.1;
  rk4_step(f, t, h, x, k1, k2, k3, k4, scratch);
  ASSERT_EQ(times.size(), 4u);
  EXPECT_EQ(times[0], t);
  EXPECT_EQ(times[1], t + 0.5 * h);
  EXPECT_EQ(times[2], t + 0.5 * h);
  EXPECT_EQ(times[3], t + h);
  // Stage states: x, x + h/2 k1, x + h/2 k2, x + h k3 (all k = (1, 2) here).
  EXPECT_EQ(states[0], State(1.0, -1.0));
  EXPECT_NEAR((states[1] - State(1.05, -0.9)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((states[2] - State(1.05, -0.9)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((states[3] - State(1.1, -0.8)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((x - State(1.1, -0.8)).norm(), 0.0, 1e-15);
  // k1 is handed back: f at the start of the step.
  EXPECT_EQ(k1, State(1.0, 2.0));
}

// x' = 4 t^3 depends on t only: RK4 is Simpson's rule, exact for cubics, so one step of any
// length from any t gives (t + h)^4 - t^4 exactly (up to rounding). Wrong stage times
// would not.
TEST(Rk4, QuadratureOfATimeDependentRightHandSideIsExactForCubics) {
  const auto f = [](double t, const State&, State& dx) {
    dx[0] = 4.0 * t * t * t;
    dx[1] = 3.0 * t * t - 2.0 * t + 1.0;
  };
  for (const double t0 : {0.0, 0.5, 2.0}) {
    for (const double h : {0.1, 0.5, 1.0}) {
      State x = State::Zero();
      State k1, k2, k3, k4, scratch;
      rk4_step(f, t0, h, x, k1, k2, k3, k4, scratch);
      const double t1 = t0 + h;
      const double expected0 = std::pow(t1, 4) - std::pow(t0, 4);
      const double expected1 = (t1 * t1 * t1 - t1 * t1 + t1) - (t0 * t0 * t0 - t0 * t0 + t0);
      EXPECT_NEAR(x[0], expected0, 1e-13 * (1.0 + std::abs(expected0))) << t0 << " " << h;
      EXPECT_NEAR(x[1], expected1, 1e-13 * (1.0 + std::abs(expected1))) << t0 << " " << h;
    }
  }
  // A quartic is not integrated exactly (the exactness above is a property of the stage
  // times, not an accident): Simpson's rule gives 25/24 for the integral 1 of 5 t^4 on [0, 1].
  const auto quartic = [](double t, const State&, State& dx) {
    dx[0] = 5.0 * t * t * t * t;
    dx[1] = 0.0;
  };
  State x = State::Zero();
  State k1, k2, k3, k4, scratch;
  rk4_step(quartic, 0.0, 1.0, x, k1, k2, k3, k4, scratch);
  // (0 + 4 * 5/16 + 5) / 6 = 25/24.
  EXPECT_NEAR(x[0], 25.0 / 24.0, 1e-15);
}

}  // namespace
}  // namespace rovsmc
