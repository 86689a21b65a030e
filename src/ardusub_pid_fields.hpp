// The PID baseline's parameter list (ardusub_pid.hpp, docs/baselines.md), internal: key, unit,
// range and meaning once, in the form of scenario_fields.hpp, for the scenario's
// controllers.NAME.law keys of law.type pid (reader, writer, key table, study lookup) and
// ardusub_pid_problem(). The defaults are ArduSub's (the struct's). A filter's cutoff must also
// be below the Nyquist frequency of the period (ardusub_pid_problem: a relation, not a range).
#pragma once

#include <numbers>

#include "rovsmc/ardusub_pid.hpp"
#include "scenario_fields.hpp"

namespace rovsmc::detail {

inline constexpr Rule kCutoff{[](double v) { return v >= 0.0; },
                              "0 <= {} < 1 / (2 period) (0: no filter)"};
inline constexpr Rule kLeanAngle{[](double v) { return v > 0.0 && v < 0.5 * std::numbers::pi; },
                                 "0 < {} < pi / 2 [rad]"};

template <class A, either<ArduSubPidParameters> P>
void fields(A& a, P& p) {
  a.number({"period", "s", kPositive, "control period (ArduSub: 1/400)"}, p.period);
  // x, y: AC_PosControl.
  a.number({"position_xy_p", "1/s", kPositive, "POSCONTROL_POS_XY_P"}, p.position_xy_p);
  a.number({"velocity_xy_p", "1/s", kPositive, "POSCONTROL_VEL_XY_P"}, p.velocity_xy_p);
  a.number({"velocity_xy_i", "1/s^2", kNonNegative, "POSCONTROL_VEL_XY_I"}, p.velocity_xy_i);
  a.number({"velocity_xy_d", "", kNonNegative, "POSCONTROL_VEL_XY_D"}, p.velocity_xy_d);
  a.number({"velocity_xy_imax", "m/s^2", kPositive, "POSCONTROL_VEL_XY_IMAX"}, p.velocity_xy_imax);
  a.number({"velocity_xy_error_filter_hz", "Hz", kCutoff, "POSCONTROL_VEL_XY_FILT_HZ"},
           p.velocity_xy_error_filter_hz);
  a.number({"velocity_xy_d_filter_hz", "Hz", kCutoff, "POSCONTROL_VEL_XY_FILT_D_HZ"},
           p.velocity_xy_d_filter_hz);
  a.number({"acceleration_xy_max", "m/s^2", kPositive, "the sqrt controller's (PILOT_ACCEL_Z)"},
           p.acceleration_xy_max);
  a.number({"speed_xy_max", "m/s", kPositive, "correction speed that limits the position error"},
           p.speed_xy_max);
  a.number({"lean_angle_max", "rad", kLeanAngle, "ANGLE_MAX: forward/lateral = lean / this"},
           p.lean_angle_max);
  // z: AC_PosControl.
  a.number({"position_z_p", "1/s", kPositive, "POSCONTROL_POS_Z_P"}, p.position_z_p);
  a.number({"velocity_z_p", "1/s", kPositive, "POSCONTROL_VEL_Z_P"}, p.velocity_z_p);
  a.number({"velocity_z_i", "1/s^2", kNonNegative, "AC_PID_Basic's I (Sub: 0)"}, p.velocity_z_i);
  a.number({"velocity_z_imax", "m/s^2", kPositive, "POSCONTROL_VEL_Z_IMAX"}, p.velocity_z_imax);
  a.number({"velocity_z_error_filter_hz", "Hz", kCutoff, "POSCONTROL_VEL_Z_FILT_HZ"},
           p.velocity_z_error_filter_hz);
  a.number({"acceleration_z_p", "throttle / (10 m/s^2)", kPositive, "POSCONTROL_ACC_Z_P"},
           p.acceleration_z_p);
  a.number({"acceleration_z_i", "throttle / (10 m/s)", kNonNegative, "POSCONTROL_ACC_Z_I"},
           p.acceleration_z_i);
  a.number({"acceleration_z_d", "throttle s / (10 m/s^2)", kNonNegative, "POSCONTROL_ACC_Z_D"},
           p.acceleration_z_d);
  a.number({"acceleration_z_imax", "throttle / 1000", kPositive, "POSCONTROL_ACC_Z_IMAX, raised"},
           p.acceleration_z_imax);
  a.number({"acceleration_z_error_filter_hz", "Hz", kCutoff, "POSCONTROL_ACC_Z_FILT_HZ"},
           p.acceleration_z_error_filter_hz);
  a.number({"throttle_filter_hz", "Hz", kCutoff, "the motors' throttle filter"},
           p.throttle_filter_hz);
  a.number({"acceleration_z_max", "m/s^2", kPositive, "the sqrt controller's (PILOT_ACCEL_Z)"},
           p.acceleration_z_max);
  a.number({"speed_z_max", "m/s", kPositive, "PILOT_VELZ_MAX"}, p.speed_z_max);
  // yaw: AC_AttitudeControl_Sub.
  a.number({"angle_yaw_p", "1/s", kPositive, "AC_ATC_SUB_ANGLE_P"}, p.angle_yaw_p);
  a.number({"yaw_acceleration_max", "rad/s^2", kPositive, "the sqrt controller's"},
           p.yaw_acceleration_max);
  a.number({"yaw_error_max", "rad", kPositive, "AC_ATTITUDE_YAW_MAX_ERROR_ANGLE"}, p.yaw_error_max);
  a.number({"rate_yaw_p", "1/(rad/s)", kPositive, "AC_ATC_SUB_RATE_YAW_P"}, p.rate_yaw_p);
  a.number({"rate_yaw_i", "1/rad", kNonNegative, "AC_ATC_SUB_RATE_YAW_I"}, p.rate_yaw_i);
  a.number({"rate_yaw_d", "s/(rad/s)", kNonNegative, "AC_ATC_SUB_RATE_YAW_D"}, p.rate_yaw_d);
  a.number({"rate_yaw_imax", "", kPositive, "AC_ATC_SUB_RATE_YAW_IMAX"}, p.rate_yaw_imax);
  a.number({"rate_yaw_target_filter_hz", "Hz", kCutoff, "AC_ATC_SUB_RATE_YAW_FILT_HZ (FLTT)"},
           p.rate_yaw_target_filter_hz);
  a.number({"rate_yaw_error_filter_hz", "Hz", kCutoff, "FLTE (Sub: 0)"},
           p.rate_yaw_error_filter_hz);
  a.number({"rate_yaw_d_filter_hz", "Hz", kCutoff, "AC_ATC_SUB_RATE_YAW_FILT_HZ (FLTD)"},
           p.rate_yaw_d_filter_hz);
}

}  // namespace rovsmc::detail
