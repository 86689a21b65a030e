// The ArduSub PID baseline (ardusub_pid.hpp). Written from reading ArduPilot's sources (paths
// and functions in the comments; docs/baselines.md); no code copied. ArduPilot runs in
// centimetres and single precision; this runs in SI and double precision, with every gain
// converted where it has units (the P and I gains of the position and velocity loops are
// 1/s and 1/s^2 in any length unit).
#include "rovsmc/ardusub_pid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "ardusub_pid_fields.hpp"
#include "estimator_fields.hpp"
#include "number_text.hpp"
#include "rovsmc/heading.hpp"
#include "rovsmc/sampled_controller.hpp"
#include "rovsmc/thrusters.hpp"
#include "rovsmc/vehicle.hpp"

namespace rovsmc {

namespace {

using detail::shortest_text;

constexpr double kGravity = 9.80665;  // GRAVITY_MSS (AP_Math/definitions.h) [m/s^2]
constexpr double kCentimetres = 100.0;
// AC_PosControl::update_z_controller: thr_out = PID(accel in cm/s^2) * 0.001 + hover.
constexpr double kThrottlePerPidUnit = 0.001;

bool usable(double v) {
  return std::isfinite(v) && std::abs(v) <= kKernelInputLimit;
}

// AP_Math's wrap_PI: the angle in [-pi, pi].
double wrap_pi(double angle) {
  return std::remainder(angle, 2.0 * std::numbers::pi);
}

// The sign of a saturated normalized output: +1 at +1, -1 at -1, else 0.
double limit_sign(double normalized) {
  return normalized >= 1.0 ? 1.0 : (normalized <= -1.0 ? -1.0 : 0.0);
}

// AC_PID::update_i's rule: at a limit, the integrator may only shrink (its sign opposite to
// the error's); within, it integrates. Then clamped to +/- imax.
double integrate(double integrator, double error, double ki, double imax, double dt, bool limited) {
  if (ki <= 0.0) return 0.0;
  if (!limited || (integrator > 0.0 && error < 0.0) || (integrator < 0.0 && error > 0.0)) {
    integrator += error * ki * dt;
  }
  return std::clamp(integrator, -imax, imax);
}

// AC_P_2D::update_all: the error vector limited in length to error_max, then the vector
// sqrt_controller (AP_Math/control.cpp): the scalar one on its length, along its direction.
Eigen::Vector2d position_xy_to_velocity(const ArduSubPidParameters& p, Eigen::Vector2d error,
                                        double dt) {
  const double error_max =
      inverse_sqrt_controller(p.speed_xy_max, p.position_xy_p, p.acceleration_xy_max);
  double length = error.norm();
  if (length > error_max) {
    error *= error_max / length;
    length = error_max;
  }
  if (!(length > 0.0)) return Eigen::Vector2d::Zero();
  return error * (sqrt_controller(length, p.position_xy_p, p.acceleration_xy_max, dt) / length);
}

bool finite(const ArduSubPidState& s) {
  return s.velocity_xy_error.allFinite() && s.velocity_xy_derivative.allFinite() &&
         s.velocity_xy_integrator.allFinite() && s.limit_xy.allFinite() &&
         std::isfinite(s.velocity_z_error) && std::isfinite(s.velocity_z_integrator) &&
         std::isfinite(s.acceleration_z_error) && std::isfinite(s.acceleration_z_derivative) &&
         std::isfinite(s.acceleration_z_integrator) && std::isfinite(s.throttle) &&
         std::isfinite(s.yaw_rate_target) && std::isfinite(s.yaw_rate_error) &&
         std::isfinite(s.yaw_rate_derivative) && std::isfinite(s.yaw_rate_integrator) &&
         s.output_limit.allFinite();
}

// The controller part of the state back to ardusub_pid_reset(), the fail-safe's memory kept.
void reset_controller(ArduSubPidState& s) {
  ArduSubPidState fresh;
  fresh.held_eta = s.held_eta;
  fresh.held_reference = s.held_reference;
  fresh.have_eta = s.have_eta;
  fresh.have_reference = s.have_reference;
  s = fresh;
}

void set(ArduSubPidOutput& out, ArduSubPidFlag flag) {
  out.flags |= static_cast<std::uint32_t>(flag);
}

// The inputs with every unusable component replaced (ardusub_pid_update's comment), and the
// fail-safe's memory updated.
struct Sane {
  Vec4 eta;
  Vec4 velocity;  // body or earth, as given
  SignalSample reference;
  double acceleration_z;
};

Sane sanitize(const ArduSubPidInputs& in, ArduSubPidState& s, ArduSubPidOutput& out) {
  Sane sane{in.measured_eta, in.velocity, in.reference, in.acceleration_z};
  for (int i = 0; i < kDof; ++i) {
    if (usable(in.measured_eta[i])) {
      s.held_eta[i] = in.measured_eta[i];
      s.have_eta[i] = true;
    } else {
      set(out, ArduSubPidFlag::measurement_held);
      sane.eta[i] = s.have_eta[i]                   ? s.held_eta[i]
                    : usable(in.reference.value[i]) ? in.reference.value[i]
                                                    : 0.0;
    }
    if (!usable(in.velocity[i])) {
      set(out, ArduSubPidFlag::velocity_zeroed);
      sane.velocity[i] = 0.0;
    }
    if (usable(in.reference.value[i])) {
      s.held_reference.value[i] = in.reference.value[i];
      if (!usable(in.reference.rate[i]) || !usable(in.reference.acceleration[i])) {
        set(out, ArduSubPidFlag::reference_held);
      }
      // A derivative: the last usable one (0 before any).
      const double rate_before = s.have_reference[i] ? s.held_reference.rate[i] : 0.0;
      const double acceleration_before =
          s.have_reference[i] ? s.held_reference.acceleration[i] : 0.0;
      sane.reference.rate[i] = usable(in.reference.rate[i]) ? in.reference.rate[i] : rate_before;
      sane.reference.acceleration[i] =
          usable(in.reference.acceleration[i]) ? in.reference.acceleration[i] : acceleration_before;
      s.held_reference.rate[i] = sane.reference.rate[i];
      s.held_reference.acceleration[i] = sane.reference.acceleration[i];
      s.have_reference[i] = true;
    } else {
      // Hold position, at rest (the kernel's rule, docs/kernel.md "Bad inputs").
      set(out, ArduSubPidFlag::reference_held);
      sane.reference.value[i] = s.have_reference[i] ? s.held_reference.value[i] : sane.eta[i];
      sane.reference.rate[i] = 0.0;
      sane.reference.acceleration[i] = 0.0;
    }
  }
  if (!usable(in.acceleration_z)) {
    set(out, ArduSubPidFlag::velocity_zeroed);
    sane.acceleration_z = 0.0;
  }
  return sane;
}

}  // namespace

double sqrt_controller(double error, double p, double second_order_limit, double dt) {
  double correction;
  if (second_order_limit <= 0.0) {
    correction = error * p;
  } else if (p == 0.0) {
    correction = std::copysign(std::sqrt(2.0 * second_order_limit * std::abs(error)), error);
  } else {
    const double linear_distance = second_order_limit / (p * p);
    const double magnitude = std::abs(error);
    correction =
        magnitude > linear_distance
            ? std::copysign(
                  std::sqrt(2.0 * second_order_limit * (magnitude - 0.5 * linear_distance)), error)
            : error * p;
  }
  if (dt > 0.0) {
    const double most = std::abs(error) / dt;
    correction = std::clamp(correction, -most, most);
  }
  return correction;
}

double inverse_sqrt_controller(double output, double p, double second_order_limit) {
  if (second_order_limit > 0.0 && p == 0.0) {
    return output * output / (2.0 * second_order_limit);
  }
  if (second_order_limit <= 0.0) return p > 0.0 ? output / p : 0.0;
  // Linear below the output p L = second_order_limit / p, the square root beyond.
  if (std::abs(output) < second_order_limit / p) return output / p;
  const double linear_distance = second_order_limit / (p * p);
  return std::copysign(0.5 * linear_distance + output * output / (2.0 * second_order_limit),
                       output);
}

double low_pass_alpha(double dt, double cutoff_hz) {
  if (!(cutoff_hz > 0.0)) return 1.0;
  return dt / (dt + 1.0 / (2.0 * std::numbers::pi * cutoff_hz));
}

namespace {

// Each filter cutoff (detail::kCutoff) against the Nyquist frequency of the period.
struct NyquistCheck {
  double period;
  std::optional<ArduSubPidProblem> problem;

  void number(const detail::Field& f, double v) {
    if (problem || f.rule.allowed.data() != detail::kCutoff.allowed.data()) return;
    const double nyquist = 0.5 / period;
    if (!(v < nyquist)) {
      const std::string name(f.key);
      problem = ArduSubPidProblem{
          name, shortest_text(v) + " is out of range",
          "0 <= " + name + " < 1 / (2 period) = " + shortest_text(nyquist) + " [Hz]"};
    }
  }
};

}  // namespace

std::optional<ArduSubPidProblem> ardusub_pid_problem(const ArduSubPidParameters& p) {
  // The ranges of the one list (ardusub_pid_fields.hpp), then the cutoffs' relation.
  if (const auto range = detail::parameter_problem(p)) {
    return ArduSubPidProblem{range->field, range->problem, range->allowed};
  }
  NyquistCheck nyquist{p.period, std::nullopt};
  detail::fields(nyquist, p);
  if (nyquist.problem) return nyquist.problem;
  for (int i = 0; i < kDof; ++i) {
    const std::string index = "[" + std::to_string(i) + "]";
    for (const auto& [name, scale] : {std::pair{"full_scale_positive", &p.full_scale_positive},
                                      std::pair{"full_scale_negative", &p.full_scale_negative}}) {
      const double v = (*scale)[i];
      if (!std::isfinite(v)) {
        return ArduSubPidProblem{std::string(name) + index,
                                 shortest_text(v) + " is not a finite number", "a finite number"};
      }
      if (!(v > 0.0)) {
        return ArduSubPidProblem{std::string(name) + index, shortest_text(v) + " is out of range",
                                 std::string(name) + " > 0 [N, N m]"};
      }
    }
  }
  return std::nullopt;
}

void validate(const ArduSubPidParameters& parameters) {
  if (const auto problem = ardusub_pid_problem(parameters)) {
    throw std::invalid_argument("ArduSubPidParameters." + problem->field + ": " + problem->problem +
                                "; allowed: " + problem->allowed);
  }
}

void set_ardusub_output_scale(const Thrusters& thrusters, ArduSubPidParameters& parameters) {
  for (int dof = 0; dof < kDof; ++dof) {
    const DofRange range = dof_range(thrusters, dof);
    if (!range.bounded()) {
      throw std::invalid_argument(
          "thrusters.saturate: the ArduSub PID maps its normalized outputs to the largest "
          "force of each DOF, and thrusters without saturation have none; allowed: "
          "saturate: true");
    }
    parameters.full_scale_positive[dof] = range.max;
    parameters.full_scale_negative[dof] = -range.min;
  }
}

ArduSubPidOutput ardusub_pid_update(const ArduSubPidParameters& p, ArduSubPidState& s,
                                    const ArduSubPidInputs& inputs, double dt) noexcept {
  ArduSubPidOutput out;
  if (!(std::isfinite(dt) && dt > 0.0 && dt <= kKernelInputLimit)) {
    set(out, ArduSubPidFlag::period_used);
    dt = p.period;
  }
  if (!finite(s)) {
    set(out, ArduSubPidFlag::state_reset);
    reset_controller(s);
  }
  const Sane in = sanitize(inputs, s, out);
  const CosSin heading = heading_cos_sin(in.eta[3]);
  const double c = heading.cos;
  const double sn = heading.sin;
  // Earth-fixed velocity (x_dot, y_dot, z_dot) and yaw rate r.
  const Vec4 v =
      inputs.velocity_frame == VelocityFrame::body ? rotate(c, sn, in.velocity) : in.velocity;
  const SignalSample& ref = in.reference;
  const bool first = s.filters_reset;
  s.filters_reset = false;

  // --- x, y: AC_PosControl::update_xy_controller ------------------------------------------
  const Eigen::Vector2d position_error(ref.value[0] - in.eta[0], ref.value[1] - in.eta[1]);
  const Eigen::Vector2d velocity_target =
      position_xy_to_velocity(p, position_error, dt) +
      Eigen::Vector2d(ref.rate[0], ref.rate[1]);  // + _vel_desired
  // AC_PID_2D::update_all: error and derivative filtered, then the integrator.
  {
    const Eigen::Vector2d raw = velocity_target - Eigen::Vector2d(v[0], v[1]);
    if (first) {
      s.velocity_xy_error = raw;
      s.velocity_xy_derivative.setZero();
    } else {
      const Eigen::Vector2d last = s.velocity_xy_error;
      s.velocity_xy_error += low_pass_alpha(dt, p.velocity_xy_error_filter_hz) * (raw - last);
      s.velocity_xy_derivative += low_pass_alpha(dt, p.velocity_xy_d_filter_hz) *
                                  ((s.velocity_xy_error - last) / dt - s.velocity_xy_derivative);
    }
    // AC_PID_2D::update_i (ArduPilot 4.6): when the growth points along the limited demand,
    // the integrator may turn but not lengthen; then its length is limited to IMAX.
    const Eigen::Vector2d growth = s.velocity_xy_error * (p.velocity_xy_i * dt);
    const double length_before = s.velocity_xy_integrator.norm();
    s.velocity_xy_integrator += growth;
    const double length_after = s.velocity_xy_integrator.norm();
    const double length_allowed = growth.dot(s.limit_xy) > 0.0
                                      ? std::min(length_before, p.velocity_xy_imax)
                                      : p.velocity_xy_imax;
    if (length_after > length_allowed) {
      s.velocity_xy_integrator *= length_allowed / length_after;
    }
    if (p.velocity_xy_i <= 0.0) s.velocity_xy_integrator.setZero();
  }
  Eigen::Vector2d acceleration_xy =
      p.velocity_xy_p * s.velocity_xy_error + s.velocity_xy_integrator +
      p.velocity_xy_d * s.velocity_xy_derivative +
      Eigen::Vector2d(ref.acceleration[0], ref.acceleration[1]);  // + _accel_desired
  // The lean-angle limit |a| <= g tan(ANGLE_MAX) (angle_rad_to_accel_mss), applied by
  // limit_accel_xy (AP_Math/control.cpp) with the feed-forward velocity: the part across it
  // first, then what is left along it. _limit_vector is the demand where it was cut, else zero.
  {
    const double accel_max = kGravity * std::tan(p.lean_angle_max);
    if (acceleration_xy.squaredNorm() > accel_max * accel_max) {
      s.limit_xy = acceleration_xy;
      const Eigen::Vector2d velocity_feed_forward(ref.rate[0], ref.rate[1]);
      const double speed = velocity_feed_forward.norm();
      if (!(speed > 0.0)) {
        acceleration_xy *= accel_max / acceleration_xy.norm();
      } else {
        const Eigen::Vector2d along_unit = velocity_feed_forward / speed;
        double along = along_unit.dot(acceleration_xy);
        Eigen::Vector2d across = acceleration_xy - along * along_unit;
        const double across_length = across.norm();
        if (across_length > accel_max) {
          across *= accel_max / across_length;
          along = 0.0;
        } else {
          const double along_max =
              std::sqrt(std::max(accel_max * accel_max - across.squaredNorm(), 0.0));
          along = std::clamp(along, -along_max, along_max);
        }
        acceleration_xy = across + along * along_unit;
      }
    } else {
      s.limit_xy.setZero();
    }
  }
  // AC_PosControl::accel_to_lean_angles, then Sub::translate_pos_control_rp (forward is minus
  // the pitch, both divided by ANGLE_MAX and constrained to it).
  const double accel_forward = c * acceleration_xy[0] + sn * acceleration_xy[1];
  const double accel_right = -sn * acceleration_xy[0] + c * acceleration_xy[1];
  const double pitch = std::atan(-accel_forward / kGravity);
  const double roll = std::atan(accel_right * std::cos(pitch) / kGravity);
  const double forward = std::clamp(-pitch / p.lean_angle_max, -1.0, 1.0);
  const double lateral = std::clamp(roll / p.lean_angle_max, -1.0, 1.0);

  // --- z (down positive): AC_PosControl::update_z_controller --------------------------------
  // AC_P_1D: the error limited to the one whose sqrt_controller output is speed_z_max.
  const double z_error_max =
      inverse_sqrt_controller(p.speed_z_max, p.position_z_p, p.acceleration_z_max);
  const double z_error = std::clamp(ref.value[2] - in.eta[2], -z_error_max, z_error_max);
  const double velocity_z_target =
      sqrt_controller(z_error, p.position_z_p, p.acceleration_z_max, dt) + ref.rate[2];
  // AC_PID_Basic (P, and I with the Sub's 0): limits from the motors' throttle limits; heave
  // at +1 (down) is the throttle's lower limit.
  const double heave_limit = s.output_limit[2];
  {
    const double raw = velocity_z_target - v[2];
    s.velocity_z_error =
        first ? raw
              : s.velocity_z_error +
                    low_pass_alpha(dt, p.velocity_z_error_filter_hz) * (raw - s.velocity_z_error);
    if (p.velocity_z_i > 0.0) {
      // AC_PID_Basic::update_i: grows only away from the limit it is at.
      if ((heave_limit >= 0.0 || s.velocity_z_error > 0.0) &&
          (heave_limit <= 0.0 || s.velocity_z_error < 0.0)) {
        s.velocity_z_integrator += s.velocity_z_error * p.velocity_z_i * dt;
      }
      s.velocity_z_integrator =
          std::clamp(s.velocity_z_integrator, -p.velocity_z_imax, p.velocity_z_imax);
    } else {
      s.velocity_z_integrator = 0.0;
    }
  }
  const double acceleration_z_target =
      p.velocity_z_p * s.velocity_z_error + s.velocity_z_integrator + ref.acceleration[2];
  // AC_PID (accel): in cm/s^2, error filtered, output in thousandths of throttle; the
  // integrator held at either throttle limit (update_all's `limit`).
  double throttle_pid;
  {
    const double raw = kCentimetres * (acceleration_z_target - in.acceleration_z);
    if (first) {
      s.acceleration_z_error = raw;
      s.acceleration_z_derivative = 0.0;
    } else {
      const double last = s.acceleration_z_error;
      s.acceleration_z_error += low_pass_alpha(dt, p.acceleration_z_error_filter_hz) * (raw - last);
      s.acceleration_z_derivative = (s.acceleration_z_error - last) / dt;
    }
    s.acceleration_z_integrator =
        integrate(s.acceleration_z_integrator, s.acceleration_z_error, p.acceleration_z_i,
                  p.acceleration_z_imax, dt, heave_limit != 0.0);
    throttle_pid = p.acceleration_z_p * s.acceleration_z_error + s.acceleration_z_integrator +
                   p.acceleration_z_d * s.acceleration_z_derivative;
  }
  // throttle = 0.001 PID + 0.5 (hover), low-passed by the motors (_throttle_filter, its output
  // kept within [0, 1]); AP_Motors6DOF mixes the bidirectional 2 (throttle - 0.5).
  s.throttle += low_pass_alpha(dt, p.throttle_filter_hz) *
                (2.0 * kThrottlePerPidUnit * throttle_pid - s.throttle);
  s.throttle = std::clamp(s.throttle, -1.0, 1.0);
  const double heave = s.throttle;

  // --- yaw: AC_AttitudeControl + AC_AttitudeControl_Sub::rate_controller_run ---------------
  // thrust_heading_rotation_angles: the heading error limited to the one whose rate demand
  // alone saturates the rate loop (1 / RAT_YAW_P), at most AC_ATTITUDE_YAW_MAX_ERROR_ANGLE.
  const double heading_error_max =
      std::min(inverse_sqrt_controller(1.0 / p.rate_yaw_p, p.angle_yaw_p, p.yaw_acceleration_max),
               p.yaw_error_max);
  const double heading_error =
      std::clamp(wrap_pi(ref.value[3] - in.eta[3]), -heading_error_max, heading_error_max);
  const double yaw_rate_target =
      sqrt_controller(heading_error, p.angle_yaw_p, p.yaw_acceleration_max, dt) +
      ref.rate[3];  // the rate feed-forward
  double yaw;
  {
    if (first) {
      s.yaw_rate_target = yaw_rate_target;
      s.yaw_rate_error = s.yaw_rate_target - v[3];
      s.yaw_rate_derivative = 0.0;
    } else {
      const double last = s.yaw_rate_error;
      s.yaw_rate_target +=
          low_pass_alpha(dt, p.rate_yaw_target_filter_hz) * (yaw_rate_target - s.yaw_rate_target);
      s.yaw_rate_error +=
          low_pass_alpha(dt, p.rate_yaw_error_filter_hz) * ((s.yaw_rate_target - v[3]) - last);
      s.yaw_rate_derivative += low_pass_alpha(dt, p.rate_yaw_d_filter_hz) *
                               ((s.yaw_rate_error - last) / dt - s.yaw_rate_derivative);
    }
    s.yaw_rate_integrator = integrate(s.yaw_rate_integrator, s.yaw_rate_error, p.rate_yaw_i,
                                      p.rate_yaw_imax, dt, s.output_limit[3] != 0.0);
    yaw = std::clamp(p.rate_yaw_p * s.yaw_rate_error + s.yaw_rate_integrator +
                         p.rate_yaw_d * s.yaw_rate_derivative,
                     -1.0, 1.0);
  }

  out.normalized = make_vec4(forward, lateral, heave, yaw);
  s.output_limit =
      make_vec4(limit_sign(forward), limit_sign(lateral), limit_sign(heave), limit_sign(yaw));
  out.velocity_target =
      make_vec4(velocity_target[0], velocity_target[1], velocity_z_target, yaw_rate_target);
  out.acceleration_target =
      make_vec4(acceleration_xy[0], acceleration_xy[1], acceleration_z_target, yaw);
  // Newtons: +1 is the DOF's largest force alone, -1 its largest negative one.
  for (int i = 0; i < kDof; ++i) {
    const double u = out.normalized[i];
    out.tau[i] = u * (u >= 0.0 ? p.full_scale_positive[i] : p.full_scale_negative[i]);
  }
  if (!out.tau.allFinite() || !out.normalized.allFinite() || !finite(s)) {
    // Only extreme usable inputs get here (every NaN was replaced): zero thrust, a clean state.
    set(out, ArduSubPidFlag::output_replaced);
    reset_controller(s);
    out.tau.setZero();
    out.normalized.setZero();
    out.velocity_target.setZero();
    out.acceleration_target.setZero();
  }
  return out;
}

}  // namespace rovsmc
