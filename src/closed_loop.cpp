#include "rovsmc/closed_loop.hpp"

namespace rovsmc {

const char* state_name(int i) {
  static constexpr const char* kNames[kStateSize] = {
      "eta.x",      "eta.y",      "eta.z",     "eta.psi",   "nu.u",      "nu.v",
      "nu.w",       "nu.r",       "thrust.u1", "thrust.u2", "thrust.u3", "thrust.u4",
      "thrust.u5",  "thrust.u6",  "thrust.u7", "thrust.u8", "thrust.u9", "thrust.u10",
      "thrust.u11", "thrust.u12", "eta_hat.x", "eta_hat.y", "eta_hat.z", "eta_hat.psi",
      "nu_hat.u",   "nu_hat.v",   "nu_hat.w",  "nu_hat.r",  "filter.x",  "filter.y",
      "filter.z",   "filter.psi", "gamma2.x",  "gamma2.y",  "gamma2.z",  "gamma2.psi",
      "K.x",        "K.y",        "K.z",       "K.psi"};
  static_assert(kMaxThrusters == 12 && kStateSize == 40, "name the new components");
  if (i == kStateSize) return "controller output";  // kControllerOutputFault (simulation.hpp)
  return (i >= 0 && i < kStateSize) ? kNames[i] : "?";
}

VehicleParameters nominal_parameters(const ClosedLoopParameters& p) {
  return p.nominal_vehicle ? *p.nominal_vehicle : scaled(p.plant, p.nominal_scale);
}

ClosedLoop::ClosedLoop(const ClosedLoopParameters& p)
    : parameters_(p),
      plant_(p.plant),
      nominal_(nominal_parameters(p)),
      thrusters_(p.thrusters),
      controller_(nominal_, thrusters_, p.controller),
      reference_(p.reference),
      disturbance_(p.disturbance),
      current_(p.current),
      has_current_(current_.enabled()) {
  Configuration& c = configuration_;
  c.sampled = p.sampling.sampled();
  c.form = control_law().form();
  c.allocation = thrusters_.allocator().parameters().method;
  c.thruster_bucket = thrusters_.bucket();
  c.sensor = !p.sensor.ideal();
  // The sampled loop integrates the plant alone; a continuous one needs a compiled law form.
  // Another composition (composition.hpp) runs as a discrete controller, in the general body.
  c.compiled = p.controller.paper_composition() &&
               (c.sampled || (c.form != LawForm::general && !p.controller.open_loop.enabled));
}

double controller_period(const ClosedLoopParameters& p, double step) {
  if (p.controller.law_type == LawType::pid) return p.controller.pid.period;
  return p.sampling.sampled() ? 1.0 / p.sampling.rate_hz : step;
}

ClosedLoopState ClosedLoop::initial_state(const InitialConditions& initial) const {
  ClosedLoopState s;
  s.eta() = initial.eta;
  s.nu() = initial.nu;
  s.thrust().setZero();
  s.controller() = controller_.initial_state(initial.eta_hat, initial.nu_hat).x;
  return s;
}

void ClosedLoop::time_signals(double t, TimeSignals& signals) const {
  signals.time = t;
  signals.reference = reference_.sample(t);
  signals.disturbance = disturbance_.value(t);
  if (has_current_) signals.current = current_.at(t);
}

void ClosedLoop::derivative(double t, const ClosedLoopState& x, ClosedLoopState& dx,
                            ClosedLoopOutputs& out) const {
  TimeSignals signals;
  time_signals(t, signals);
  derivative(signals, x, dx, out);
}

void ClosedLoop::derivative(const TimeSignals& signals, const ClosedLoopState& x,
                            ClosedLoopState& dx, ClosedLoopOutputs& out) const {
  derivative_inline(signals, x, dx, out);
}

void ClosedLoop::derivative(const TimeSignals& signals, const ClosedLoopState& x,
                            const PositionMeasurement& measured, ClosedLoopState& dx,
                            ClosedLoopOutputs& out) const {
  derivative_inline(signals, x, measured, dx, out);
}

void ClosedLoop::plant_derivative(const TimeSignals& signals, const ClosedLoopState& x,
                                  const ThrustVector& command, ClosedLoopState& dx) const {
  plant_derivative_inline(signals, x, command, dx);
}

void ClosedLoop::plant_derivative_in_current(const TimeSignals& signals, const ClosedLoopState& x,
                                             double c, double s, const ThrustVector& command,
                                             ClosedLoopState& dx) const {
  // Body frame; the earth-fixed disturbance and current rotated in by the true heading.
  const Vec4 nu = x.nu();
  const Vec4 thrust_force = thrusters_.body_force(x.thrust());
  const Vec4 disturbance = rotate_transposed(c, s, signals.disturbance);
  const Vec3& v_c = signals.current.velocity;
  const Vec3& v_c_dot = signals.current.rate;
  // nu_c = J^T(psi) (V_c, 0): the current has no yaw part.
  const Vec4 nu_c = rotate_transposed(c, s, Vec4(v_c[0], v_c[1], v_c[2], 0.0));
  // nu_c_dot = d/dt (J^T V_c) = J^T V_c_dot + r (dJ^T/dpsi) V_c
  //          = J^T V_c_dot + r (v_c, -u_c, 0, 0).
  const Vec4 nu_c_dot = rotate_transposed(c, s, Vec4(v_c_dot[0], v_c_dot[1], v_c_dot[2], 0.0)) +
                        nu[3] * Vec4(nu_c[1], -nu_c[0], 0.0, 0.0);
  dx.eta() = rotate(c, s, nu);
  dx.nu() = plant_.acceleration_in_current(nu, nu - nu_c, nu_c_dot, thrust_force + disturbance);
  thrusters_.lag_derivative(x.thrust(), command, dx.thrust());
}

}  // namespace rovsmc
