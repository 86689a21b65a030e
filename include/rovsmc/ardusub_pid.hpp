// The PID baseline as ArduSub runs it (issue 25): the cascades of ArduPilot's AC_PosControl
// (x, y, z) and AC_AttitudeControl_Sub (yaw) with the Sub defaults, at ArduSub's 400 Hz, and
// ArduSub's normalized outputs turned into body forces and moments for the allocation.
//
//   x, y (earth frame, AC_PosControl::update_xy_controller):
//     e_p = (x_d, y_d) - (x, y), length limited to the error that gives speed_xy_max
//     v_t = sqrt_controller(e_p, POSXY_P, accel_xy_max, dt) + (x_d_dot, y_d_dot)
//     a_t = PID_2D(v_t - v, VELXY_P/I/D, IMAX, 5-Hz error and D filters) + (x_d_ddot, y_d_ddot)
//     a_t limited to g tan(ANGLE_MAX), across the feed-forward velocity first (limit_accel_xy)
//     body: a_f = c a_x + s a_y, a_r = -s a_x + c a_y   (accel_to_lean_angles)
//     pitch = atan(-a_f / g), roll = atan(a_r cos(pitch) / g)
//     forward = -pitch / ANGLE_MAX, lateral = roll / ANGLE_MAX, each in [-1, 1]
//                                                          (Sub::translate_pos_control_rp)
//   z (down positive here; ArduPilot's is up, and every z quantity of the cascade is odd in it):
//     v_t = sqrt_controller(z_d - z, POSZ_P, accel_z_max, dt) + z_d_dot   (error limited)
//     a_t = P(v_t - w, VELZ_P) + z_d_ddot                       (AC_PID_Basic, Sub: no I)
//     throttle - 0.5 = 0.001 PID(a_t - a_meas in cm/s^2; ACCZ_P 0.5, I 0.1, IMAX, 20-Hz error)
//     heave = 2 (throttle - 0.5) after the motors' 2-Hz throttle filter, in [-1, 1]
//                         (AP_Motors_Class::get_throttle_bidirectional, read by AP_Motors6DOF)
//   yaw (AC_AttitudeControl::update_ang_vel_target_from_att_error, ..._Sub::rate_controller_run):
//     e = wrap(psi_d - psi) limited to the error that saturates the rate loop, at most 45 deg
//     r_t = sqrt_controller(e, ANGLE_P 6, clamp(ACCEL_Y_MAX / 2, 10, 120 deg/s^2), dt) + psi_d_dot
//     yaw = PID(r_t - r; RAT_YAW_P 0.18, I 0.018, IMAX 0.222, 5-Hz target and D filters)
//   tau_j = u_j F_j+ (u_j >= 0) or u_j F_j- (u_j < 0): ArduSub's output 1.0 of a DOF drives
//   every thruster of that DOF at full output (AP_Motors6DOF::output_armed_stabilizing*: motor
//   = factor x input, clamped to [-1, 1]), which on a layout is the largest force or moment the
//   DOF can reach alone, dof_range() (thrusters.hpp). docs/baselines.md has the sources.
//
// Anti-windup as ArduPilot does it: while its loop's output was at a limit in the previous step,
// an integrator may only shrink (AC_PID::update_i; AC_PID_Basic's z velocity one only move away
// from the limit it is at; AC_PID_2D's may turn but not lengthen when it grows along the limited
// demand). The limits are each DOF's normalized output at +/-1, i.e. the thrusters' (ArduSub sets
// the throttle limit; for forward/lateral the lean-angle limit; for yaw the multicopter mixers'
// limit.yaw, which AP_Motors6DOF leaves false: our deviation, so that no integrator winds up at a
// thrust limit).
//
// The step allocates nothing, throws nothing and fails safe (docs/kernel.md, "Bad inputs"):
// unusable inputs are replaced for that step and flagged, a non-finite state is reset, and tau
// is always finite and within [-F-, F+] per DOF.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "rovsmc/signals.hpp"
#include "rovsmc/types.hpp"

namespace rovsmc {

class Thrusters;

/// ArduPilot's sqrt_controller (AP_Math/control.cpp): p e for |e| <= L = second_order_limit /
/// p^2, sgn(e) sqrt(2 second_order_limit (|e| - L / 2)) beyond, so that the rate it asks for
/// can be stopped within second_order_limit; continuous with a continuous slope at |e| = L.
/// second_order_limit <= 0: p e; p = 0: sgn(e) sqrt(2 second_order_limit |e|). With dt > 0
/// the result is limited to |e| / dt (it never asks to cross zero within one step).
double sqrt_controller(double error, double p, double second_order_limit, double dt);

/// The error at which sqrt_controller (dt = 0) gives `output` (> 0): ArduPilot's
/// inv_sqrt_controller, which AC_P_1D::set_limits uses to turn a speed limit into an error
/// limit.
double inverse_sqrt_controller(double output, double p, double second_order_limit);

/// ArduPilot's calc_lowpass_alpha_dt (AP_Math/AP_Math.cpp): the gain of one step of the
/// first-order low-pass y += alpha (x - y) at sample time dt [s] and cutoff [Hz]: dt / (dt +
/// 1 / (2 pi cutoff)); 1 (no filter) for a cutoff <= 0.
double low_pass_alpha(double dt, double cutoff_hz);

/// Every gain, limit and filter of the cascade. Defaults: ArduSub's (file and macro in each
/// comment), converted to SI where the gain has units; docs/baselines.md lists them.
struct ArduSubPidParameters {
  double period = 1.0 / 400.0;  ///< control period [s]: MAIN_LOOP_RATE 400 (ArduSub/config.h)

  // x, y: AC_PosControl.cpp, the ArduSub block of its defaults.
  double position_xy_p = 1.0;  ///< POSCONTROL_POS_XY_P [1/s]
  double velocity_xy_p = 1.0;  ///< POSCONTROL_VEL_XY_P [1/s]
  double velocity_xy_i = 0.5;  ///< POSCONTROL_VEL_XY_I [1/s^2]
  double velocity_xy_d = 0.0;  ///< POSCONTROL_VEL_XY_D [-]
  /// POSCONTROL_VEL_XY_IMAX 1000 cm/s^2 [m/s^2]: the length of the integrator vector
  double velocity_xy_imax = 10.0;
  double velocity_xy_error_filter_hz = 5.0;  ///< POSCONTROL_VEL_XY_FILT_HZ [Hz], 0: off
  double velocity_xy_d_filter_hz = 5.0;      ///< POSCONTROL_VEL_XY_FILT_D_HZ [Hz], 0: off
  /// The sqrt controller's acceleration: mode_poshold.cpp passes PILOT_ACCEL_Z (default
  /// PILOT_ACCEL_Z_DEFAULT 100 cm/s^2, ArduSub/config.h) to set_max_speed_accel_NE_cm [m/s^2]
  double acceleration_xy_max = 1.0;
  /// Correction speed that limits the position error (set_correction_speed_accel_NE_cm gets
  /// PILOT_SPEED; ours, not read from ArduSub) [m/s]
  double speed_xy_max = 2.0;
  /// ANGLE_MAX: DEFAULT_ANGLE_MAX 4500 cd (ArduSub/config.h) [rad]; forward/lateral = lean
  /// angle / this, and the acceleration limit is g tan(this)
  double lean_angle_max = 0.78539816339744830962;

  // z: AC_PosControl.cpp, ArduSub block.
  double position_z_p = 3.0;                ///< POSCONTROL_POS_Z_P [1/s]
  double velocity_z_p = 8.0;                ///< POSCONTROL_VEL_Z_P [1/s]
  double velocity_z_i = 0.0;                ///< AC_PID_Basic's I: none in the Sub defaults [1/s^2]
  double velocity_z_imax = 10.0;            ///< POSCONTROL_VEL_Z_IMAX 1000 cm/s^2 [m/s^2]
  double velocity_z_error_filter_hz = 5.0;  ///< POSCONTROL_VEL_Z_FILT_HZ [Hz], 0: off
  double acceleration_z_p = 0.5;            ///< POSCONTROL_ACC_Z_P [throttle / (1000 cm/s^2)]
  double acceleration_z_i = 0.1;            ///< POSCONTROL_ACC_Z_I [throttle / (1000 cm/s)]
  double acceleration_z_d = 0.0;            ///< POSCONTROL_ACC_Z_D [throttle s / (1000 cm/s^2)]
  /// POSCONTROL_ACC_Z_IMAX 100, raised by update_z_controller to hover x 1000 = 500 (the
  /// hover throttle of a neutrally buoyant sub is 0.5) [thousandths of throttle]
  double acceleration_z_imax = 500.0;
  double acceleration_z_error_filter_hz = 20.0;  ///< POSCONTROL_ACC_Z_FILT_HZ [Hz], 0: off
  /// The motors' throttle filter: AC_PosControl::update_z_controller passes
  /// POSCONTROL_THROTTLE_CUTOFF_FREQ_HZ 2 to set_throttle_out, and AP_Motors low-passes the
  /// throttle with it (_throttle_filter) before the mixer reads it [Hz], 0: off
  double throttle_filter_hz = 2.0;
  /// The sqrt controller's acceleration: PILOT_ACCEL_Z 100 cm/s^2 (set_max_speed_accel_U_cm)
  double acceleration_z_max = 1.0;
  double speed_z_max = 5.0;  ///< PILOT_VELZ_MAX 500 cm/s (ArduSub/config.h) [m/s]

  // yaw: AC_AttitudeControl_Sub.h and AC_AttitudeControl.h.
  double angle_yaw_p = 6.0;  ///< AC_ATC_SUB_ANGLE_P [1/s]
  /// The sqrt controller's angular acceleration: AC_ATC_SUB_ACCEL_Y_MAX 110000 cd/s^2, halved
  /// and clamped to [AC_ATTITUDE_ACCEL_Y_CONTROLLER_MIN, _MAX] = [10, 120] deg/s^2 [rad/s^2]
  double yaw_acceleration_max = 2.0943951023931954923;
  /// The heading error is limited to min(inverse_sqrt_controller(1 / rate_yaw_p, angle_yaw_p,
  /// yaw_acceleration_max), this): AC_AttitudeControl::thrust_heading_rotation_angles with
  /// AC_ATTITUDE_YAW_MAX_ERROR_ANGLE 45 deg [rad]
  double yaw_error_max = 0.78539816339744830962;
  double rate_yaw_p = 0.18;                ///< AC_ATC_SUB_RATE_YAW_P [1 / (rad/s)]
  double rate_yaw_i = 0.018;               ///< AC_ATC_SUB_RATE_YAW_I [1 / rad]
  double rate_yaw_d = 0.0;                 ///< AC_ATC_SUB_RATE_YAW_D [s / (rad/s)]
  double rate_yaw_imax = 0.222;            ///< AC_ATC_SUB_RATE_YAW_IMAX [normalized yaw]
  double rate_yaw_target_filter_hz = 5.0;  ///< AC_ATC_SUB_RATE_YAW_FILT_HZ (FLTT) [Hz], 0: off
  double rate_yaw_error_filter_hz = 0.0;   ///< FLTE: 0 in the Sub constructor [Hz]
  double rate_yaw_d_filter_hz = 5.0;       ///< AC_ATC_SUB_RATE_YAW_FILT_HZ (FLTD) [Hz], 0: off

  /// Body force (X, Y, Z) [N] and moment N [N m] at a normalized output of +1 and of -1 (as
  /// magnitudes, > 0): from a layout, ardusub_output_scale(). Defaults: placeholders of 1.
  Vec4 full_scale_positive = Vec4::Ones();
  Vec4 full_scale_negative = Vec4::Ones();
};

/// What is wrong with one field, for a message "ArduSubPidParameters.<field>: <problem>;
/// allowed: <allowed>".
struct ArduSubPidProblem {
  std::string field;
  std::string problem;
  std::string allowed;
};

/// The first invalid field, or none: every value finite; period, the P gains of the position
/// and angle loops, velocity_xy_p, velocity_z_p, acceleration_z_p, rate_yaw_p, the limits
/// (imax, speed, acceleration) and full scales > 0; I and D gains and filter cutoffs >= 0; a
/// cutoff below the Nyquist frequency 1 / (2 period); 0 < lean_angle_max < pi / 2.
std::optional<ArduSubPidProblem> ardusub_pid_problem(const ArduSubPidParameters& parameters);

/// Throws std::invalid_argument with the message of ardusub_pid_problem's problem, if any.
void validate(const ArduSubPidParameters& parameters);

/// full_scale_positive / _negative from a layout's dof_range (the largest force or moment of
/// each DOF alone within the thrust limits). Throws std::invalid_argument when the thrusters do
/// not saturate (the range is unbounded: no full scale).
void set_ardusub_output_scale(const Thrusters& thrusters, ArduSubPidParameters& parameters);

/// Which frame ArduSubPidInputs::velocity is given in.
enum class VelocityFrame : std::uint8_t {
  body,   ///< nu = (u, v, w, r), body-fixed, as the observers estimate it
  earth,  ///< (x_dot, y_dot, z_dot, r), earth-fixed (NED)
};

/// One step's inputs.
struct ArduSubPidInputs {
  Vec4 measured_eta = Vec4::Zero();  ///< (x, y, z, psi), earth-fixed NED [m, rad]
  Vec4 velocity = Vec4::Zero();      ///< the estimator's velocity, in `velocity_frame`
  VelocityFrame velocity_frame = VelocityFrame::body;
  /// eta_d, eta_d_dot (the velocity feed-forward) and eta_d_ddot (the acceleration
  /// feed-forward, AC_PosControl's _accel_desired; zero if the caller has none).
  SignalSample reference{Vec4::Zero(), Vec4::Zero(), Vec4::Zero()};
  /// Measured vertical acceleration, earth-fixed, down positive [m/s^2]: what ArduSub's accel
  /// loop reads from the IMU (get_z_accel_cmss). Without an accelerometer, 0.
  double acceleration_z = 0.0;
};

/// Bits of ArduSubPidOutput::flags: what one step replaced.
enum class ArduSubPidFlag : std::uint32_t {
  measurement_held = 1u << 0,  ///< a measured component not usable: the last usable one
  velocity_zeroed = 1u << 1,   ///< a velocity component (or acceleration_z) not usable: 0
  reference_held = 1u << 2,    ///< a reference component not usable: held (kernel's rule)
  period_used = 1u << 3,       ///< dt not finite or <= 0: parameters.period used
  state_reset = 1u << 4,       ///< the state was not finite: reset
  output_replaced = 1u << 5,   ///< a non-finite output: zero tau
};

/// The explicit state of the controller: every integrator and filter, and the limit flags the
/// last output set (ArduPilot reads the motors' limits of the previous output).
struct ArduSubPidState {
  // x, y velocity PID (AC_PID_2D): filtered error, filtered derivative, integrator [m/s^2].
  Eigen::Vector2d velocity_xy_error = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_xy_derivative = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_xy_integrator = Eigen::Vector2d::Zero();
  /// The acceleration demand where it was cut by the lean-angle limit, else zero (the
  /// integrator does not grow along it: _limit_vector).
  Eigen::Vector2d limit_xy = Eigen::Vector2d::Zero();
  // z velocity P (AC_PID_Basic) [m/s, m/s^2].
  double velocity_z_error = 0.0;
  double velocity_z_integrator = 0.0;
  // z acceleration PID (AC_PID), in ArduPilot's units: error [cm/s^2], derivative [cm/s^3],
  // integrator [thousandths of throttle].
  double acceleration_z_error = 0.0;
  double acceleration_z_derivative = 0.0;
  double acceleration_z_integrator = 0.0;
  /// The filtered throttle as the mixer reads it, bidirectional and down positive, in [-1, 1]:
  /// 2 (0.5 - throttle); 0 (ArduSub's relax_U_controller(0.5)) after a reset.
  double throttle = 0.0;
  // yaw rate PID (AC_PID): filtered target [rad/s], error [rad/s], derivative [rad/s^2],
  // integrator [normalized yaw].
  double yaw_rate_target = 0.0;
  double yaw_rate_error = 0.0;
  double yaw_rate_derivative = 0.0;
  double yaw_rate_integrator = 0.0;
  /// +1 / -1: that DOF's normalized output (forward, lateral, heave, yaw) was at +1 / -1 in
  /// the last step; 0 within.
  Vec4 output_limit = Vec4::Zero();
  /// The filters take their first input as is (AC_PID's _reset_filter); set by reset.
  bool filters_reset = true;
  // The fail-safe's memory: the last usable measurement and reference, per DOF.
  Vec4 held_eta = Vec4::Zero();
  SignalSample held_reference{Vec4::Zero(), Vec4::Zero(), Vec4::Zero()};
  Eigen::Matrix<bool, kDof, 1> have_eta = Eigen::Matrix<bool, kDof, 1>::Constant(false);
  Eigen::Matrix<bool, kDof, 1> have_reference = Eigen::Matrix<bool, kDof, 1>::Constant(false);
};

/// One step's outputs.
struct ArduSubPidOutput {
  Vec4 tau = Vec4::Zero();  ///< body X, Y, Z [N] and N [N m], within [-F-, F+] per DOF
  /// ArduSub's normalized outputs: forward, lateral (starboard), heave (down), yaw, each in
  /// [-1, 1] (heave: minus the bidirectional throttle, which is up positive).
  Vec4 normalized = Vec4::Zero();
  /// The targets of the cascade: earth-fixed velocity (x, y, z) and yaw rate [m/s, rad/s].
  Vec4 velocity_target = Vec4::Zero();
  /// Earth-fixed acceleration demand (x, y after the lean-angle limit; z) [m/s^2] and the
  /// yaw rate PID's output [normalized].
  Vec4 acceleration_target = Vec4::Zero();
  std::uint32_t flags = 0;  ///< ArduSubPidFlag bits; 0: every input used as given

  bool has(ArduSubPidFlag flag) const noexcept {
    return (flags & static_cast<std::uint32_t>(flag)) != 0;
  }
};

/// The state to start from: integrators and filters zero, filters to be re-initialized by
/// the first step, nothing held.
inline ArduSubPidState ardusub_pid_reset() {
  return {};
}

/// One control step of `dt` [s] (nominally parameters.period; a dt that is not finite or not
/// > 0 is replaced by it). `parameters` must pass ardusub_pid_problem. Any input values:
/// unusable ones (non-finite, or beyond the kernel's kKernelInputLimit, sampled_controller.hpp)
/// are replaced and flagged: a measured component by the last usable one (before any, the
/// reference's), a velocity component by 0, a reference component as the kernel does (eta_d by
/// the last usable with zero derivatives; a derivative by the last usable, 0 before any).
ArduSubPidOutput ardusub_pid_update(const ArduSubPidParameters& parameters, ArduSubPidState& state,
                                    const ArduSubPidInputs& inputs, double dt) noexcept;

}  // namespace rovsmc
