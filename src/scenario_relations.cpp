// The scenario reader's relations between values (scenario_reader.hpp), checked after every
// value is read or set: the step grid of the run, the sensor and the sampled controllers, the
// inertia of the plant and the nominal model, the lags the integrator must resolve, the
// open-loop commands and the thrust allocation against the layout. Each message is located at
// the first of the keys involved that the user gave.
#include <array>
#include <cmath>
#include <string>
#include <string_view>

#include "current_knots.hpp"
#include "excitation_fields.hpp"
#include "rovsmc/csv_log.hpp"
#include "rovsmc/scenario.hpp"
#include "rovsmc/sensor.hpp"
#include "rovsmc/thrusters.hpp"
#include "rovsmc/time_grid.hpp"
#include "rovsmc/vehicle.hpp"
#include "scenario_fields.hpp"
#include "scenario_reader.hpp"
#include "scenario_tree.hpp"

namespace rovsmc::detail {

void Reader::check_relations(const Scenario& s) const {
  check_simulation(s.simulation);
  check_vehicle(s.loop);
  check_time_constants(s);
  check_sensor(s);
  check_sampling(s);
  check_compositions(s);
  check_open_loop(s);
  check_allocation(s);
  // The current's Gauss-Markov knots over the run (current.hpp): a bounded table.
  const GaussMarkovParameters& g = s.loop.current.gauss_markov;
  if (g.enabled() && current_knots(s.simulation.duration, g.sample_period) > kMaxCurrentKnots) {
    fail_relation({"current.gauss_markov.sample_period", "simulation.duration"},
                  "current.gauss_markov.sample_period",
                  number_text(g.sample_period) + " makes " +
                      rounded(current_knots(s.simulation.duration, g.sample_period)) +
                      " knots over simulation.duration = " + number_text(s.simulation.duration),
                  "duration / sample_period + 2 <= 1e7 knots: a longer sample_period");
  }
}

void Reader::check_simulation(const SimulationSettings& s) const {
  if (s.step > s.duration) {
    fail_relation(
        {"simulation.step", "simulation.duration"}, "simulation.step",
        number_text(s.step) + " is longer than simulation.duration = " + number_text(s.duration),
        "0 < step <= duration");
  }
  // Steps are counted in int64 and times computed as k h: keep k exact in a double.
  constexpr double kMaxSteps = 9007199254740992.0;  // 2^53
  if (s.duration / s.step > kMaxSteps) {
    fail_relation({"simulation.step", "simulation.duration"}, "simulation.step",
                  number_text(s.step) + " makes " + rounded(s.duration / s.step) +
                      " steps of simulation.duration = " + number_text(s.duration),
                  "at most 2^53 steps");
  }
  check_multiple("simulation.duration", s.duration, s.step);
  // Work: refused before it starts, so a mistyped step or duration costs nothing.
  const double steps = std::round(s.duration / s.step);
  if (steps > limits_.max_steps) {
    fail_relation(
        {"simulation.step", "simulation.duration"}, "simulation.step",
        number_text(s.step) + " makes " + rounded(steps) +
            " RK4 steps per controller of simulation.duration = " + number_text(s.duration),
        "at most " + rounded(limits_.max_steps) +
            " steps per run: increase simulation.step or shorten "
            "simulation.duration (--force lifts this limit)");
  }
  if (s.log_interval < s.step) {
    fail_relation(
        {"simulation.log_interval", "simulation.step"}, "simulation.log_interval",
        number_text(s.log_interval) + " is shorter than simulation.step = " + number_text(s.step),
        "step <= log_interval <= duration");
  }
  if (s.log_interval > s.duration) {
    fail_relation({"simulation.log_interval", "simulation.duration"}, "simulation.log_interval",
                  number_text(s.log_interval) +
                      " is longer than simulation.duration = " + number_text(s.duration),
                  "step <= log_interval <= duration");
  }
  check_multiple("simulation.log_interval", s.log_interval, s.step);
  if (const double bytes = estimated_csv_bytes(s); bytes > limits_.max_csv_bytes) {
    const double rows = std::floor(steps / std::round(s.log_interval / s.step)) + 1.0;
    fail_relation({"simulation.log_interval", "simulation.duration", "simulation.step"},
                  "simulation.log_interval",
                  number_text(s.log_interval) + " logs " + rounded(rows) +
                      " rows per controller of simulation.duration = " + number_text(s.duration) +
                      ", a CSV of about " + bytes_text(bytes),
                  "at most " + bytes_text(limits_.max_csv_bytes) +
                      " of CSV per controller: increase simulation.log_interval or shorten "
                      "simulation.duration (--force lifts this limit)");
  }
  if (s.settling_time >= s.duration) {
    fail_relation({"simulation.settling_time", "simulation.duration"}, "simulation.settling_time",
                  number_text(s.settling_time) + " is not before the end of the run " +
                      "(simulation.duration = " + number_text(s.duration) + ")",
                  "0 <= settling_time < duration");
  }
}

// value = k step for an integer k (whole_steps: the run has k steps of `step`).
void Reader::check_multiple(std::string_view path, double value, double step) const {
  const double n = value / step;
  if (whole_steps(n)) return;
  const double below = std::floor(n) * step;
  const double above = std::ceil(n) * step;
  std::string examples = below > 0.0 ? rounded(below) + " or " + rounded(above) : rounded(above);
  fail_relation(
      {path, "simulation.step"}, path,
      number_text(value) + " is not an integer multiple of simulation.step = " + number_text(step) +
          " (" + rounded(n) + " steps)",
      "an integer multiple of step (" + std::string(kWholeStepsRule) + "), e.g. " + examples);
}

// M = diag(m - X_udot, m - Y_vdot, m - Z_wdot, I_z - N_rdot) must be positive definite, for
// the plant and for the nominal model the observer and the controller invert.
void Reader::check_vehicle(const ClosedLoopParameters& loop) const {
  struct Term {
    std::string_view added;  // the key of the added mass (kAddedMass)
    std::string_view rigid;
    std::string_view formula;
  };
  const std::array<std::string_view, kDof>& added = kAddedMass.names;
  const Term kTerms[kDof] = {{added[0], "mass", "m - X_udot"},
                             {added[1], "mass", "m - Y_vdot"},
                             {added[2], "mass", "m - Z_wdot"},
                             {added[3], "inertia_z", "I_z - N_rdot"}};
  const VehicleParameters nominal = nominal_parameters(loop);
  // nominal_scale x plant can overflow a parameter that is finite in the plant (a nominal
  // block's values are read as finite numbers).
  const bool nominal_finite = std::isfinite(nominal.mass) && std::isfinite(nominal.weight) &&
                              std::isfinite(nominal.buoyancy) && std::isfinite(nominal.inertia_z) &&
                              nominal.added_mass.vec().allFinite() &&
                              nominal.linear_damping.vec().allFinite() &&
                              nominal.quadratic_damping.vec().allFinite();
  if (!nominal_finite) {
    fail_relation({"nominal_scale"}, "nominal_scale",
                  number_text(loop.nominal_scale) +
                      " makes a parameter of the nominal model nominal_scale x vehicle infinite",
                  "nominal_scale x every vehicle parameter finite (|value| <= 1.8e308)");
  }
  const Vec4 plant_inertia = VehicleModel(loop.plant).inertia();
  const Vec4 nominal_inertia = VehicleModel(nominal).inertia();
  const Vec4 plant_added = loop.plant.added_mass.vec();
  const Vec4 nominal_added = nominal.added_mass.vec();
  for (int i = 0; i < kDof; ++i) {
    const Term& t = kTerms[i];
    const std::string added_path = "vehicle.added_mass." + std::string(t.added);
    const std::string rigid_path = "vehicle." + std::string(t.rigid);
    const std::string allowed = std::string(t.added) + " < " + std::string(t.rigid) +
                                " (the inertia matrix M must be positive definite)";
    if (!(plant_inertia[i] > 0.0)) {
      fail_relation({added_path, rigid_path}, added_path,
                    number_text(plant_added[i]) + " makes the inertia " + std::string(t.formula) +
                        " = " + rounded(plant_inertia[i]) + " non-positive",
                    allowed);
    }
    if (nominal_inertia[i] > 0.0) continue;
    if (loop.nominal_vehicle) {
      // Located at the nominal model's own keys, else at the plant's (its defaults' source).
      const std::string nominal_added_path = "nominal_" + added_path;
      fail_relation(
          {nominal_added_path, "nominal_" + rigid_path, added_path, rigid_path}, nominal_added_path,
          number_text(nominal_added[i]) + " makes the nominal inertia " + std::string(t.formula) +
              " = " + rounded(nominal_inertia[i]) + " non-positive",
          allowed);
    }
    fail_relation({added_path, rigid_path, "nominal_scale"}, added_path,
                  number_text(plant_added[i]) + " makes the nominal inertia nominal_scale (" +
                      std::string(t.formula) + ") = " + rounded(nominal_inertia[i]) +
                      " non-positive",
                  allowed);
  }
}

// First-order lags integrated by RK4 with step h are accurate only for T >= h (and unstable
// for T < h / 2.79): the integrator must resolve them.
void Reader::check_time_constants(const Scenario& s) const {
  const double h = s.simulation.step;
  const ThrusterParameters& thrusters = s.loop.thrusters;
  const std::string allowed =
      "time_constant >= step (the propeller lag must be resolved by the integrator)";
  if (thrusters.layout.empty() && thrusters.time_constant < h) {
    fail_relation({"thrusters.time_constant", "simulation.step"}, "thrusters.time_constant",
                  number_text(thrusters.time_constant) +
                      " is shorter than simulation.step = " + number_text(h),
                  allowed);
  }
  for (std::size_t i = 0; i < thrusters.layout.size(); ++i) {
    const double t = thrusters.layout[i].time_constant;
    if (t >= h) continue;
    // Located at the thruster's own key, else at the section's (the default it took).
    const std::string path = "thrusters.layout[" + std::to_string(i) + "].time_constant";
    fail_relation({path, "thrusters.time_constant", "simulation.step"}, path,
                  number_text(t) + " is shorter than simulation.step = " + number_text(h), allowed);
  }
  for (const NamedController& c : s.controllers) {
    const std::string path = "controllers." + c.name + ".observer.filter_time_constant";
    const double t = c.parameters.observer.filter_time_constant;
    if (t < h) {
      fail_relation({path, "simulation.step"}, path,
                    number_text(t) + " is shorter than simulation.step = " + number_text(h),
                    "filter_time_constant >= step (the equivalent-injection filter must be "
                    "resolved by the integrator)");
    }
  }
}

// The sensor's clock must fit the plant's step grid (sensor.hpp states the rules).
void Reader::check_sensor(const Scenario& s) const {
  const auto problem = sensor_problem(s.loop.sensor, s.simulation.step, "simulation.step");
  if (!problem) return;
  const std::string path = "sensor." + problem->field;
  fail_relation({path, "simulation.step"}, path, problem->problem, problem->allowed);
}

// A sampled controller's period 1 / rate_hz is a whole number of simulation steps, and its
// kernel's sub-step resolves the equivalent-injection filter (as the plant step must).
void Reader::check_sampling(const Scenario& s) const {
  const double h = s.simulation.step;
  for (const NamedController& c : s.controllers) {
    if (!c.sampling.sampled()) continue;
    const std::string path = "controllers." + c.name + ".rate_hz";
    const double rate = c.sampling.rate_hz;
    const double n = 1.0 / (rate * h);  // steps per period
    const double whole = std::round(n);
    if (!(whole >= 1.0) || !whole_steps(n)) {
      std::string nearest;
      if (n < 1.0) {
        nearest = rounded(1.0 / h);
      } else {
        const double slower = 1.0 / (std::ceil(n) * h);
        const double faster = 1.0 / (std::floor(n) * h);
        nearest = rounded(faster) + " or " + rounded(slower);
      }
      fail_relation({path, "simulation.step"}, path,
                    number_text(rate) + " Hz has a period of " + rounded(n) +
                        " steps of simulation.step = " + number_text(h),
                    "1 / rate_hz an integer multiple of simulation.step (rate_hz <= " +
                        rounded(1.0 / h) + "); nearest: " + nearest);
    }
    if (c.sampling.substeps == 0 && whole > 100000.0) {
      fail_relation({path, "simulation.step"}, path,
                    number_text(rate) + " Hz has a period of " + rounded(whole) +
                        " steps, and as many kernel sub-steps by default",
                    "at most 100000 sub-steps: a higher rate_hz, or substeps given explicitly");
    }
    if (!c.parameters.paper_composition()) continue;  // no kernel sub-steps: check_compositions
    const int substeps = c.sampling.resolved_substeps(h);
    const double substep = whole * h / substeps;
    const double t_f = c.parameters.observer.filter_time_constant;
    if (substep > t_f) {
      const std::string sub_path = "controllers." + c.name + ".substeps";
      fail_relation({sub_path, path, "controllers." + c.name + ".observer.filter_time_constant"},
                    sub_path,
                    std::to_string(substeps) + " sub-steps of the period " +
                        number_text(whole * h) + " s are " + rounded(substep) +
                        " s long, more than observer.filter_time_constant = " + number_text(t_f),
                    "substeps >= period / filter_time_constant = " + rounded(whole * h / t_f) +
                        " (the kernel's sub-step must resolve the filter)");
    }
  }
}

// A composition other than the paper's (composition.hpp) is a discrete controller: no kernel
// sub-steps, no open loop; pid runs at its law.period (not rate_hz), no shorter than a plant
// step, with filters below its Nyquist frequency, on thrusters that saturate (its full scale).
void Reader::check_compositions(const Scenario& s) const {
  const double h = s.simulation.step;
  for (const NamedController& c : s.controllers) {
    const ControllerParameters& p = c.parameters;
    if (p.paper_composition()) continue;
    const std::string path = join("controllers", c.name);
    const std::string law_type = path + ".law.type";
    const std::string observer_type = path + ".observer.type";
    const std::string composition =
        std::string("observer.type ") + name(p.estimator) + " with law.type " + name(p.law_type);
    if (p.open_loop.enabled) {
      fail_relation(
          {law_type, observer_type}, path,
          "preset open_loop runs no estimator and no law, and " + composition + " is given",
          "the open loop without observer.type and law.type");
    }
    if (c.sampling.substeps != 0 || c.sampling.integrator != Integrator::rk4) {
      const std::string k =
          join(path, c.sampling.substeps != 0 ? kSamplingSubsteps.key : kSamplingIntegrator.key);
      fail_relation({k}, k,
                    "kernel sub-steps are the paper's sampled observer's, and this controller is " +
                        composition,
                    "neither substeps nor integrator (the estimator steps once per update)");
    }
    if (p.law_type != LawType::pid) continue;
    if (c.sampling.sampled()) {
      const std::string k = join(path, kSamplingRate.key);
      fail_relation({k}, k, "pid runs at its law.period, and rate_hz is given",
                    "law.period: 1 / rate_hz instead (ArduSub's: 0.0025)");
    }
    const std::string period = path + ".law.period";
    if (!(p.pid.period >= h)) {
      fail_relation(
          {period, "simulation.step"}, period,
          number_text(p.pid.period) + " s is shorter than simulation.step = " + number_text(h),
          "law.period >= simulation.step");
    }
    if (const auto problem = ardusub_pid_problem(p.pid)) {
      const std::string k = path + ".law." + problem->field;
      fail_relation({k, period}, k, problem->problem, problem->allowed);
    }
    if (!s.loop.thrusters.saturate) {
      fail_relation({"thrusters.saturate", law_type}, law_type,
                    "pid maps its normalized outputs to each DOF's largest force, and the "
                    "thrusters do not saturate",
                    "thrusters.saturate: true with law.type pid");
    }
  }
}

void Reader::check_open_loop(const Scenario& s) const {
  const int n = static_cast<int>(resolved_layout(s.loop.thrusters).size());
  for (const NamedController& c : s.controllers) {
    const OpenLoopParameters& o = c.parameters.open_loop;
    if (!o.enabled || !o.direct_thrust) continue;
    const std::string excitation = join(join("controllers", c.name), kOpenLoopExcitation.key);
    for (int i = 0; i < o.excitation_count; ++i) {
      const ExcitationParameters& e = o.excitations[static_cast<std::size_t>(i)];
      if (e.thruster <= n) continue;
      const std::string p =
          excitation + "[" + std::to_string(i) + "]." + std::string(kExcitationThruster.key);
      fail_relation(
          {excitation}, p,
          "thruster " + std::to_string(e.thruster) + " of a layout of " + std::to_string(n),
          "1 to " + std::to_string(n) + " (the layout's order)");
    }
    // Thruster excitations without `thrust`: the constant commands are zero.
    if (o.thrust_count == n || (o.thrust_count == 0 && o.excitation_count > 0)) continue;
    const std::string p = join(join("controllers", c.name), "thrust");
    fail_relation(
        {p}, p,
        std::to_string(o.thrust_count) + " commands for " + std::to_string(n) + " thrusters",
        "one command per thruster of the layout (" + std::to_string(n) + ")");
  }
}

// thrusters.allocation.thrust_weights: one number, or one per thruster of the layout.
void Reader::check_allocation(const Scenario& s) const {
  const ThrusterParameters& t = s.loop.thrusters;
  const auto problem = layout_problem(t);
  if (!problem) return;
  const std::string p = join("thrusters", problem->key);
  fail_relation({p}, p, problem->problem, problem->allowed);
}

}  // namespace rovsmc::detail
