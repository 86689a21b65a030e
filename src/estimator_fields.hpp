// The estimators' parameter lists (docs/estimators.md), internal: key, unit, range and meaning
// once, in the form of scenario_fields.hpp, whose archives (RangeCheck today; the reader,
// writer and key table when the planned controllers.NAME.observer.type: levant | kalman |
// ideal reads them) visit them. levant_problem() and kalman_problem() check them.
#pragma once

#include "rovsmc/kalman_estimator.hpp"
#include "rovsmc/levant_differentiator.hpp"
#include "scenario_fields.hpp"

namespace rovsmc::detail {

template <class A, either<LevantParameters> P>
void fields(A& a, P& p) {
  a.per_dof({"lipschitz", "m/s^2, rad/s^2", kPositive, "L, bound of |y''| per DOF"}, p.lipschitz);
  a.number({"lambda1", "", kPositive, "gain of |e|^(1/2) sgn(e) (Levant 2003: 1.5)"}, p.lambda1);
  a.number({"lambda0", "", kPositive, "gain of sgn(e) (Levant 2003: 1.1)"}, p.lambda0);
}

// The filter's period is not a scenario key: in a controller it is the controller's (each
// update predicts over the time since the last one, composition_controller.hpp).
inline constexpr Field kKalmanPeriod{"period", "s", kPositive, "T, one predict + update per T"};

template <class A, either<KalmanParameters> P>
void fields(A& a, P& p) {
  a.per_dof({"acceleration_psd", "(m/s^2)^2 s, (rad/s^2)^2 s", kPositive,
             "q, spectral density of the body-frame acceleration noise"},
            p.acceleration_psd);
  a.per_dof({"measurement_std", "m, rad", kPositive, "std of the measured position (R)"},
            p.measurement_std);
  a.per_dof({"initial_position_std", "m, rad", kPositive, "sqrt of P(0), eta block"},
            p.initial_position_std);
  a.per_dof({"initial_velocity_std", "m/s, rad/s", kPositive, "sqrt of P(0), nu block"},
            p.initial_velocity_std);
}

/// The first field of `parameters` out of its range, as a ParameterProblem.
template <class P>
std::optional<ParameterProblem> parameter_problem(const P& parameters) {
  RangeCheck check;
  fields(check, parameters);
  if (!check.problem) return std::nullopt;
  return ParameterProblem{check.problem->field, check.problem->problem, check.problem->allowed};
}

}  // namespace rovsmc::detail
