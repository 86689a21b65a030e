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
      disturbance_(p.disturbance) {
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

}  // namespace rovsmc
