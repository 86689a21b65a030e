#include "rovsmc/closed_loop.hpp"

namespace rovsmc {

const char* state_name(int i) {
  static constexpr const char* kNames[kStateSize] = {
      "eta.x",      "eta.y",     "eta.z",       "eta.psi",    "nu.u",      "nu.v",      "nu.w",
      "nu.r",       "thrust.u1", "thrust.u2",   "thrust.u3",  "thrust.u4", "thrust.u5", "eta_hat.x",
      "eta_hat.y",  "eta_hat.z", "eta_hat.psi", "nu_hat.u",   "nu_hat.v",  "nu_hat.w",  "nu_hat.r",
      "filter.x",   "filter.y",  "filter.z",    "filter.psi", "gamma2.x",  "gamma2.y",  "gamma2.z",
      "gamma2.psi", "K.x",       "K.y",         "K.z",        "K.psi"};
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
      observer_(nominal_, p.controller.observer),
      law_(nominal_, p.controller.law),
      reference_(p.reference),
      disturbance_(p.disturbance) {}

ClosedLoopState ClosedLoop::initial_state(const InitialConditions& initial) const {
  ClosedLoopState s;
  s.eta() = initial.eta;
  s.nu() = initial.nu;
  s.thrust().setZero();
  const ObserverState o = observer_.initial_state(initial.eta_hat, initial.nu_hat);
  s.eta_hat() = o.eta_hat;
  s.nu_hat() = o.nu_hat;
  s.filter() = o.z;
  s.gamma2() = o.gamma2;
  s.switching_gain() = parameters_.controller.law.gain.initial;
  return s;
}

void ClosedLoop::derivative(double t, const ClosedLoopState& x, ClosedLoopState& dx,
                            ClosedLoopOutputs& out) const {
  // Heading: the true one for the plant; the observer and controller see it measured (exact).
  const double psi = x.eta()[3];
  const double c = std::cos(psi);
  const double s = std::sin(psi);

  // Controller: eta_hat, nu_hat and the reference give tau; allocation gives f_cmd.
  const SignalSample reference = reference_.sample(t);
  ControlOutput control;
  law_.evaluate(x.eta_hat(), x.nu_hat(), c, s, reference, x.switching_gain(), control);
  out.reference = reference.value;
  out.tau = control.tau;
  out.sliding_variable = control.sliding_variable;
  out.command = thrusters_.allocate(control.tau);

  // Plant, body frame, with the earth-fixed disturbance rotated in.
  const Vec4 nu = x.nu();
  const Vec4 thrust_force = thrusters_.body_force(x.thrust());
  const Vec4 disturbance = rotate_transposed(c, s, disturbance_.value(t));
  dx.eta() = rotate(c, s, nu);
  dx.nu() = plant_.acceleration(nu, thrust_force + disturbance);
  dx.thrust() = thrusters_.lag_derivative(x.thrust(), out.command);

  // Observer, driven by the measured position and the force it believes is applied.
  ObserverState o{x.eta_hat(), x.nu_hat(), x.filter(), x.gamma2()};
  ObserverState o_rate;
  observer_.derivative(o, x.eta(), c, s, thrusters_.body_force(out.command), o_rate);
  dx.eta_hat() = o_rate.eta_hat;
  dx.nu_hat() = o_rate.nu_hat;
  dx.filter() = o_rate.z;
  dx.gamma2() = o_rate.gamma2;

  // Switching gain of the law (zero rate when fixed).
  dx.switching_gain() =
      parameters_.controller.law.gain.derivative(x.switching_gain(), control.sliding_variable);
}

}  // namespace rovsmc
