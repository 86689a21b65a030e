#include "rovsmc/controller.hpp"

#include <charconv>
#include <stdexcept>
#include <string>

#include "number_text.hpp"

namespace rovsmc {

namespace {

std::string number_text(double v) {
  return detail::shortest_text(v);
}

[[noreturn]] void reject(const std::string& field, const std::string& value,
                         const std::string& allowed) {
  throw std::invalid_argument("ControllerKernelParameters." + field + ": " + value +
                              " is out of range; allowed: " + allowed);
}

// Field names are `prefix` + `name` (+ "[i]" for a DOF), and every string is built only on a
// rejection: a valid configuration is checked without allocating (the sampled simulation
// builds its kernel inside simulate(), which allocates nothing).
template <class Accepts>
void check(const char* prefix, const char* name, double v, Accepts accepts, const char* allowed) {
  if (!std::isfinite(v) || !accepts(v)) {
    reject(std::string(prefix) + name, number_text(v), allowed);
  }
}

template <class Accepts>
void check(const char* prefix, const char* name, const Vec4& v, Accepts accepts,
           const char* allowed) {
  for (int i = 0; i < kDof; ++i) {
    if (!std::isfinite(v[i]) || !accepts(v[i])) {
      reject(std::string(prefix) + name + "[" + std::to_string(i) + "]", number_text(v[i]),
             allowed);
    }
  }
}

const auto positive = [](double v) { return v > 0.0; };
const auto non_negative = [](double v) { return v >= 0.0; };
const auto any = [](double) { return true; };

void check_gain(const char* prefix, const GainLaw& g) {
  check(prefix, ".initial", g.initial, any, "a finite number");
  if (g.adaptive) {
    check(prefix, ".rate", g.rate, positive, "rate > 0 (adaptive gain)");
    check(prefix, ".leakage", g.leakage, positive, "leakage > 0 (adaptive gain)");
  }
}

}  // namespace

void validate(const ControllerKernelParameters& p) {
  check("", "period", p.period, positive, "period > 0 [s]");
  if (p.substeps < 1 || p.substeps > 100000) {
    reject("substeps", std::to_string(p.substeps), "1 <= substeps <= 100000");
  }
  if (p.integrator != Integrator::rk4 && p.integrator != Integrator::euler) {
    reject("integrator", std::to_string(static_cast<int>(p.integrator)),
           "Integrator::rk4 or Integrator::euler");
  }

  // Nominal model: finite, inertia M0 = diag(m - X_udot, ...) positive definite.
  const VehicleParameters& v = p.nominal_vehicle;
  check("", "nominal_vehicle.mass", v.mass, positive, "mass > 0 [kg]");
  check("", "nominal_vehicle.inertia_z", v.inertia_z, positive, "inertia_z > 0 [kg m^2]");
  check("", "nominal_vehicle.weight", v.weight, non_negative, "weight >= 0 [N]");
  check("", "nominal_vehicle.buoyancy", v.buoyancy, non_negative, "buoyancy >= 0 [N]");
  const auto damping = [](double d) { return d <= 0.0; };
  check("", "nominal_vehicle.linear_damping", v.linear_damping.vec(), damping,
        "<= 0 (SNAME sign convention: D > 0)");
  check("", "nominal_vehicle.quadratic_damping", v.quadratic_damping.vec(), damping,
        "<= 0 (SNAME sign convention: D > 0)");
  const Vec4 added = v.added_mass.vec();
  check("", "nominal_vehicle.added_mass", added, any, "a finite number");
  const Vec4 inertia = VehicleModel(v).inertia();
  for (int i = 0; i < kDof; ++i) {
    if (!(inertia[i] > 0.0)) {
      reject("nominal_vehicle.added_mass[" + std::to_string(i) + "]", number_text(added[i]),
             "a value that keeps the inertia m - X_udot (I_z - N_rdot for yaw) > 0");
    }
  }

  const ThrusterParameters& t = p.thrusters;
  check(
      "", "thrusters.angle_deg", t.angle_deg, [](double a) { return a > 0.0 && a < 90.0; },
      "0 < angle_deg < 90");
  check("", "thrusters.lever_arm", t.lever_arm, positive, "lever_arm > 0 [m]");
  check("", "thrusters.max_forward", t.max_forward, positive, "max_forward > 0 [N]");
  check(
      "", "thrusters.max_backward", t.max_backward, [](double b) { return b < 0.0; },
      "max_backward < 0 [N]");
  check("", "thrusters.time_constant", t.time_constant, positive, "time_constant > 0 [s]");

  const ObserverParameters& o = p.controller.observer;
  check("", "controller.observer.gamma1", o.gamma1, positive, "gamma1 > 0");
  check_gain("controller.observer.gamma2", o.gamma2);
  check("", "controller.observer.filter_time_constant", o.filter_time_constant, positive,
        "filter_time_constant > 0 [s]");
  const ControlLawParameters& l = p.controller.law;
  check(
      "", "controller.law.alpha", l.alpha,
      [](double a) { return a == 1.0 || (a > 1.0 && a < 2.0); },
      "alpha = 1 (SMC) or 1 < alpha < 2 (terminal surface)");
  check("", "controller.law.beta", l.beta, positive, "beta > 0");
  check("", "controller.law.k1", l.k1, non_negative, "k1 >= 0");
  check("", "controller.law.k2", l.k2, non_negative, "k2 >= 0");
  check(
      "", "controller.law.phi", l.phi, [](double f) { return f > 0.0 && f < 1.0; }, "0 < phi < 1");
  check("", "controller.law.boundary_layer", l.boundary_layer, non_negative, "boundary_layer >= 0");
  check_gain("controller.law.gain", l.gain);

  // The sub-step must resolve the equivalent-injection filter (z_dot = -z / T_f; explicit Euler is
  // stable for h < 2 T_f).
  const double h = p.period / p.substeps;
  if (h > o.filter_time_constant) {
    reject("substeps", std::to_string(p.substeps),
           "substeps >= period / controller.observer.filter_time_constant = " +
               number_text(p.period / o.filter_time_constant) +
               " (the sub-step period / substeps = " + number_text(h) +
               " s must not exceed the filter time constant)");
  }
}

namespace {
const ControllerKernelParameters& validated(const ControllerKernelParameters& p) {
  validate(p);
  return p;
}

// The law's output, once per update, out of line: inlined, its four preset bodies would share
// update() with the sub-step loop, which then runs with fewer free registers.
[[gnu::noinline]] void output_of(const OutputFeedbackLaw& law, const ControllerState& state,
                                 const PositionMeasurement& y, const SignalSample& reference,
                                 ControllerOutput& out) {
  law.output(state, y.cos_psi, y.sin_psi, reference, out);
}
}  // namespace

OutputFeedbackController::OutputFeedbackController(const ControllerKernelParameters& p)
    : parameters_(validated(p)),
      law_(VehicleModel(p.nominal_vehicle), Thrusters(p.thrusters), p.controller),
      substep_(p.period / p.substeps) {
  reset(Vec4::Zero(), Vec4::Zero());
}

void OutputFeedbackController::reset(const Vec4& eta_hat0, const Vec4& nu_hat0) noexcept {
  state_ = law_.initial_state(eta_hat0, nu_hat0);
  held_ = ControllerOutput{};
  result_ = ControllerKernelResult{};
  updates_ = 0;
}

const ControllerKernelResult& OutputFeedbackController::update(
    double t, const Vec4& measured_eta, const SignalSample& reference) noexcept {
  const PositionMeasurement y = PositionMeasurement::of(measured_eta);
  if (updates_ > 0) {
    // 1. [t_(k-1), t_k]: y_k, f_(k-1) and s_(k-1) held; N sub-steps of h = T / N.
    const ControllerInputs held = law_.inputs(y, held_.command, held_.sliding_variable);
    // (Inlined into both loops: the sub-steps are a serial chain, and a call per evaluation
    // would put the state through memory twice.)
    const auto rhs = [&](double, const ControllerState& x, ControllerState& rate)
        __attribute__((always_inline)) {
      law_.derivative(x, held, rate);
    };
    ControllerState k1;
    if (parameters_.integrator == Integrator::euler) {
      ControllerState x = state_;
      for (int i = 0; i < parameters_.substeps; ++i) euler_step(rhs, 0.0, substep_, x, k1);
      state_ = x;
    } else {
      ControllerState k2, k3, k4, scratch;
      for (int i = 0; i < parameters_.substeps; ++i) {
        rk4_step(rhs, 0.0, substep_, state_, k1, k2, k3, k4, scratch);
      }
    }
  }
  // 2. Output at t_k from the updated estimate, the measured heading and r_k.
  output_of(law_, state_, y, reference, held_);
  ++updates_;

  result_.time = t;
  result_.command = held_.command;
  result_.tau = held_.tau;
  result_.eta_hat = state_.eta_hat();
  result_.nu_hat = state_.nu_hat();
  result_.sliding_variable = held_.sliding_variable;
  result_.switching_gain = state_.switching_gain();
  result_.gamma2 = state_.gamma2();
  return result_;
}

const ControllerKernelResult& OutputFeedbackController::update(double t, const Vec4& measured_eta,
                                                               const Vec4& eta_d,
                                                               const Vec4& eta_d_dot,
                                                               const Vec4& eta_d_ddot) noexcept {
  return update(t, measured_eta, SignalSample{eta_d, eta_d_dot, eta_d_ddot});
}

}  // namespace rovsmc
