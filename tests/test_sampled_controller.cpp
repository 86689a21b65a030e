// The sampled-data kernel: one copy of the controller's math shared with the continuous loop,
// its timing semantics, its configuration checks, and sampled simulations that approach the
// continuous paper run as the rate goes up.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "rovsmc/closed_loop.hpp"
#include "rovsmc/rk4.hpp"
#include "rovsmc/sampled_controller.hpp"
#include "rovsmc/simulation.hpp"

namespace rovsmc {
namespace {

bool same_bits(const Vec4& a, const Vec4& b) {
  for (int i = 0; i < kDof; ++i) {
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  }
  return true;
}

SignalSample reference_at(double t) {
  return SineSignal(uniform_sine(0.1, 0.05)).sample(t);
}

// --- Defaults ----------------------------------------------------------------------------------

TEST(ControllerDefaults, DefaultControllerParametersIsAntsmc) {
  const ControllerParameters d;
  const ControllerParameters a = antsmc_preset();
  EXPECT_EQ(d.observer.gamma1, a.observer.gamma1);
  EXPECT_EQ(d.observer.gamma2.adaptive, a.observer.gamma2.adaptive);
  EXPECT_EQ(d.observer.gamma2.initial, a.observer.gamma2.initial);
  EXPECT_EQ(d.observer.gamma2.rate, a.observer.gamma2.rate);
  EXPECT_EQ(d.observer.gamma2.leakage, a.observer.gamma2.leakage);
  EXPECT_EQ(d.observer.filter_time_constant, a.observer.filter_time_constant);
  EXPECT_EQ(d.law.alpha, a.law.alpha);
  EXPECT_EQ(d.law.beta, a.law.beta);
  EXPECT_EQ(d.law.k1, a.law.k1);
  EXPECT_EQ(d.law.k2, a.law.k2);
  EXPECT_EQ(d.law.phi, a.law.phi);
  EXPECT_EQ(d.law.boundary_layer, a.law.boundary_layer);
  EXPECT_EQ(d.law.gain.adaptive, a.law.gain.adaptive);
  EXPECT_EQ(d.law.gain.initial, a.law.gain.initial);
  EXPECT_EQ(d.law.gain.rate, a.law.gain.rate);
  EXPECT_EQ(d.law.gain.leakage, a.law.gain.leakage);
}

// --- One copy of the math ----------------------------------------------------------------------

TEST(OutputFeedbackLaw, ClosedLoopControllerRatesAreTheLawsRates) {
  // The closed loop's controller part is OutputFeedbackLaw::output/derivative, bit for bit.
  const ClosedLoop loop;
  ClosedLoopState x = loop.initial_state();
  x.x += ClosedLoopState::Vector::LinSpaced(-0.3, 0.4);  // every branch away from zero
  TimeSignals signals;
  loop.time_signals(1.3, signals);
  ClosedLoopState dx;
  ClosedLoopOutputs out;
  loop.derivative(signals, x, dx, out);

  const OutputFeedbackLaw& law = loop.controller();
  const ControllerState state{x.controller()};
  const PositionMeasurement y = PositionMeasurement::of(x.eta());
  ControllerOutput control;
  law.output(0.0, state, y.cos_psi, y.sin_psi, signals.reference, control);
  ControllerState rate;
  law.derivative(state, law.inputs(y, control.command, control.sliding_variable), rate);
  EXPECT_TRUE(same_bits(out.tau, control.tau));
  EXPECT_TRUE(out.command == control.command);
  EXPECT_TRUE(dx.controller() == rate.x);
}

TEST(OutputFeedbackLaw, MeasuredPositionIsAnInput) {
  // With the measurement equal to the true eta, the sensor overload is the paper's loop.
  const ClosedLoop loop;
  ClosedLoopState x = loop.initial_state();
  x.x += ClosedLoopState::Vector::LinSpaced(-0.2, 0.5);
  TimeSignals signals;
  loop.time_signals(0.7, signals);
  ClosedLoopState a, b;
  ClosedLoopOutputs oa, ob;
  loop.derivative(signals, x, a, oa);
  loop.derivative(signals, x, PositionMeasurement::of(x.eta()), b, ob);
  EXPECT_TRUE(a.x == b.x);
  // A different measurement moves the observer and the law, not the plant.
  Vec4 offset(0.01, -0.02, 0.0, 0.05);
  loop.derivative(signals, x, PositionMeasurement::of(Vec4(x.eta() + offset)), b, ob);
  EXPECT_TRUE(a.eta() == b.eta());
  EXPECT_TRUE(a.nu() == b.nu());
  EXPECT_FALSE(a.eta_hat() == b.eta_hat());
}

// --- Kernel timing -----------------------------------------------------------------------------

TEST(Kernel, FirstUpdateIsTheOutputOfTheResetEstimate) {
  SampledController kernel;
  const Vec4 eta_hat0 = Vec4::Constant(0.05), nu_hat0 = Vec4::Constant(-0.2);
  kernel.reset(eta_hat0, nu_hat0);
  const Vec4 y(-0.2, -0.1, 0.05, 0.3);
  const SignalSample r = reference_at(0.0);
  const SampledControllerResult out = kernel.update(0.0, y, r);

  const OutputFeedbackLaw& law = kernel.law();
  ControllerOutput expected;
  law.output(0.0, law.initial_state(eta_hat0, nu_hat0), std::cos(y[3]), std::sin(y[3]), r,
             expected);
  EXPECT_TRUE(same_bits(out.tau, expected.tau));
  EXPECT_TRUE(out.command == expected.command);
  EXPECT_TRUE(out.eta_hat == eta_hat0);
  EXPECT_EQ(kernel.updates(), 1);
}

TEST(Kernel, LaterUpdatesIntegrateTheLatestMeasurementWithTheHeldCommand) {
  SampledControllerParameters p;
  p.period = 0.01;
  p.substeps = 4;
  SampledController kernel(p);
  kernel.reset(Vec4::Zero(), Vec4::Constant(-0.2));
  const SampledControllerResult first = kernel.update(0.0, Vec4::Constant(-0.2), reference_at(0.0));
  const ControllerState before = kernel.state();
  const Vec4 y1(-0.19, -0.18, -0.2, -0.21);
  const SignalSample r1 = reference_at(0.01);
  const SampledControllerResult second = kernel.update(0.01, y1, r1);

  // By hand: 4 RK4 steps of h = T/4 on the law's derivative with y1, f_0 and s_0 held.
  const OutputFeedbackLaw& law = kernel.law();
  const ControllerInputs held =
      law.inputs(PositionMeasurement::of(y1), first.command, first.sliding_variable);
  using V = ControllerState::Vector;
  const auto rhs = [&](double, const V& x, V& rate) {
    ControllerState r;
    law.derivative(ControllerState{x}, held, r);
    rate = r.x;
  };
  V x = before.x, k1, k2, k3, k4, scratch;
  for (int i = 0; i < 4; ++i) rk4_step(rhs, 0.0, 0.0025, x, k1, k2, k3, k4, scratch);
  EXPECT_TRUE(kernel.state().x == x);
  ControllerOutput expected;
  law.output(0.0, ControllerState{x}, std::cos(y1[3]), std::sin(y1[3]), r1, expected);
  EXPECT_TRUE(same_bits(second.tau, expected.tau));
  EXPECT_EQ(second.time, 0.01);

  // reset() starts over: the next update is a first one again.
  kernel.reset(Vec4::Zero(), Vec4::Constant(-0.2));
  const SampledControllerResult again = kernel.update(0.0, Vec4::Constant(-0.2), reference_at(0.0));
  EXPECT_TRUE(same_bits(again.tau, first.tau));
}

TEST(Kernel, EulerSubstepsAreForwardEulerOnTheSameDerivative) {
  SampledControllerParameters p;
  p.period = 0.01;
  p.substeps = 8;
  p.integrator = Integrator::euler;
  SampledController kernel(p);
  SampledControllerParameters p_rk4 = p;
  p_rk4.integrator = Integrator::rk4;
  SampledController rk4(p_rk4);
  for (SampledController* k : {&kernel, &rk4}) {
    k->reset(Vec4::Zero(), Vec4::Constant(-0.2));
    k->update(0.0, Vec4::Constant(-0.2), reference_at(0.0));
  }
  const SampledControllerResult first = kernel.result();
  const ControllerState before = kernel.state();
  const Vec4 y1(-0.19, -0.18, -0.2, -0.21);
  const SignalSample r1 = reference_at(0.01);
  const SampledControllerResult second = kernel.update(0.01, y1, r1);
  rk4.update(0.01, y1, r1);

  // By hand: 8 steps x += h f(x) of h = T/8, with y1, f_0 and s_0 held.
  const OutputFeedbackLaw& law = kernel.law();
  const ControllerInputs held =
      law.inputs(PositionMeasurement::of(y1), first.command, first.sliding_variable);
  ControllerState::Vector x = before.x;
  for (int i = 0; i < 8; ++i) {
    ControllerState rate;
    law.derivative(ControllerState{x}, held, rate);
    x += 0.00125 * rate.x;
  }
  // Equal up to the compiler's contraction of a * b + c into one FMA, which can differ
  // between the kernel's loop and this one (seen: 3.5e-18 on K).
  EXPECT_LT((kernel.state().x - x).cwiseAbs().maxCoeff(), 1e-15 * (1.0 + x.cwiseAbs().maxCoeff()))
      << (kernel.state().x - x).transpose();
  ControllerOutput expected;
  law.output(0.0, kernel.state(), std::cos(y1[3]), std::sin(y1[3]), r1, expected);
  EXPECT_TRUE(same_bits(second.tau, expected.tau));
  // The method matters: RK4 over the same period lands elsewhere.
  EXPECT_GT((rk4.state().x - x).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Kernel, ReferenceGivenApartIsTheSame) {
  SampledController a, b;
  for (int k = 0; k < 50; ++k) {
    const double t = 0.01 * k;
    const SignalSample r = reference_at(t);
    const Vec4 y = Vec4::Constant(-0.2 + 0.003 * k);
    const SampledControllerResult ra = a.update(t, y, r);
    const SampledControllerResult rb = b.update(t, y, r.value, r.rate, r.acceleration);
    ASSERT_TRUE(same_bits(ra.tau, rb.tau));
  }
}

TEST(Kernel, SubstepsTakeTheirCompiledBodyWithTheGeneralBodysBits) {
  // update() integrates its sub-steps in the body compiled for a closed loop (every controller
  // but open loop; sampled_controller.cpp), and that body gives the general one's bits: the
  // same kernel with detail::use_general_substeps, update by update, over the three presets,
  // a boundary layer, an adaptive gamma2 with a fixed K, Euler sub-steps and a few sub-steps.
  struct Case {
    const char* name;
    ControllerParameters controller;
    Integrator integrator;
    int substeps;
  };
  ControllerParameters boundary_layer = ntsmc_preset();
  boundary_layer.law.boundary_layer = Vec4::Constant(0.02);
  ControllerParameters adaptive_gamma2 = ntsmc_preset();
  adaptive_gamma2.observer.gamma2 = antsmc_preset().observer.gamma2;
  const Case cases[] = {
      {"antsmc", antsmc_preset(), Integrator::rk4, 50},
      {"ntsmc", ntsmc_preset(), Integrator::rk4, 50},
      {"smc", smc_preset(), Integrator::rk4, 50},
      {"ntsmc, boundary layer 0.02", boundary_layer, Integrator::rk4, 50},
      {"ntsmc, adaptive gamma2", adaptive_gamma2, Integrator::rk4, 50},
      {"antsmc, Euler", antsmc_preset(), Integrator::euler, 40},
      {"smc, Euler", smc_preset(), Integrator::euler, 40},
      {"antsmc, 3 sub-steps", antsmc_preset(), Integrator::rk4, 3},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    SampledControllerParameters p;
    p.controller = c.controller;
    p.integrator = c.integrator;
    p.substeps = c.substeps;
    SampledController compiled(p), general(p);
    detail::use_general_substeps(general);
    for (SampledController* k : {&compiled, &general}) k->reset(Vec4::Zero(), Vec4::Zero());
    for (int k = 0; k < 300; ++k) {
      const double t = 0.01 * k;
      const SignalSample r = reference_at(t);
      // A measurement that crosses the estimate: the observer's sgn terms switch.
      const Vec4 y = r.value + 0.02 * Vec4(std::sin(7.0 * t), std::cos(5.0 * t),
                                           std::sin(3.0 * t + 1.0), std::cos(11.0 * t));
      const SampledControllerResult& a = compiled.update(t, y, r);
      const SampledControllerResult& b = general.update(t, y, r);
      ASSERT_EQ(compiled.substeps_compiled(), k > 0) << "update " << k;
      ASSERT_FALSE(general.substeps_compiled()) << "update " << k;
      ASSERT_TRUE(a.status.ok() && b.status.ok()) << "update " << k;
      for (int i = 0; i < kControllerStateSize; ++i) {
        ASSERT_EQ(std::bit_cast<std::uint64_t>(compiled.state().x[i]),
                  std::bit_cast<std::uint64_t>(general.state().x[i]))
            << "update " << k << ", state " << i;
      }
      ASSERT_TRUE(same_bits(a.tau, b.tau)) << "update " << k;
      ASSERT_TRUE(a.command == b.command) << "update " << k;
    }
  }
  // Open loop has no compiled body: the general one, whose sub-steps leave the state alone.
  SampledControllerParameters p;
  p.controller = open_loop_preset();
  SampledController open_loop(p);
  open_loop.update(0.0, Vec4::Zero(), reference_at(0.0));
  const ControllerState before = open_loop.state();
  open_loop.update(0.01, Vec4::Constant(0.1), reference_at(0.01));
  EXPECT_FALSE(open_loop.substeps_compiled());
  EXPECT_TRUE(open_loop.state().x == before.x);
  // reset() forgets which body the sub-steps took.
  SampledController kernel;
  kernel.update(0.0, Vec4::Zero(), reference_at(0.0));
  kernel.update(0.01, Vec4::Zero(), reference_at(0.01));
  EXPECT_TRUE(kernel.substeps_compiled());
  kernel.reset(Vec4::Zero(), Vec4::Zero());
  EXPECT_FALSE(kernel.substeps_compiled());
}

// --- Configuration -----------------------------------------------------------------------------

std::string construction_error(const SampledControllerParameters& p) {
  try {
    SampledController c(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument";
  return "";
}

TEST(KernelConfiguration, BadValuesAreRejectedAtConstructionWithFieldAndRange) {
  SampledControllerParameters p;
  p.period = -0.01;
  EXPECT_EQ(construction_error(p),
            "SampledControllerParameters.period: -0.01 is out of range; allowed: period > 0 [s]");
  p = {};
  p.period = std::nan("");
  EXPECT_NE(
      construction_error(p).find("period: nan is not a finite number; allowed: a finite number"),
      std::string::npos);
  p = {};
  p.substeps = 0;
  EXPECT_EQ(construction_error(p),
            "SampledControllerParameters.substeps: 0 is out of range; allowed: an integer, 1 <= "
            "substeps <= 100000");
  p = {};
  p.substeps = 1;  // h = 10 ms > T_f = 5 ms
  EXPECT_NE(construction_error(p).find("substeps >= period / "
                                       "controller.observer.filter_time_constant = 2"),
            std::string::npos);
  p = {};
  p.integrator = static_cast<Integrator>(7);
  EXPECT_EQ(construction_error(p),
            "SampledControllerParameters.integrator: 7 is out of range; allowed: Integrator::rk4 "
            "or Integrator::euler");
  p = {};
  p.controller.law.alpha[2] = 2.5;
  EXPECT_EQ(construction_error(p),
            "SampledControllerParameters.controller.law.alpha[2]: 2.5 is out of range; allowed: "
            "1 (SMC) or 1 < alpha < 2 (a terminal surface needs alpha inside (1, 2))");
  p = {};
  p.controller.law.gain.leakage[0] = 0.0;
  EXPECT_NE(construction_error(p).find("controller.law.gain.leakage[0]: 0"), std::string::npos);
  p = {};
  p.controller.observer.gamma1[3] = -1.0;
  EXPECT_NE(construction_error(p).find("controller.observer.gamma1[3]: -1"), std::string::npos);
  p = {};
  p.nominal_vehicle.added_mass.surge = 10.0;  // m - X_udot < 0
  EXPECT_NE(construction_error(p).find("nominal_vehicle.added_mass[0]: 10"), std::string::npos);
  p = {};
  p.thrusters.max_backward = 1.0;
  EXPECT_NE(construction_error(p).find("thrusters.max_backward: 1 is out of range"),
            std::string::npos);
  EXPECT_NO_THROW(SampledController{SampledControllerParameters{}});
}

// --- Sampled-data simulation --------------------------------------------------------------------

// The true positions of a run, one per millisecond.
struct Positions : LogSink {
  std::vector<Vec4> eta;
  void write(const LogRow& row) override { eta.push_back(row.state->eta()); }
};

SimulationResult run(const ControllerParameters& controller, const ControllerSampling& sampling,
                     double duration, LogSink* sink = nullptr) {
  ClosedLoopParameters p;
  p.controller = controller;
  p.sampling = sampling;
  SimulationSettings settings;
  settings.duration = duration;
  settings.settling_time = duration > 5.0 ? 5.0 : 0.0;
  return simulate(ClosedLoop(p), {}, settings, sink);
}

// max |eta_sampled - eta_continuous| over the first half second.
SimulationResult run(const ControllerParameters& controller, double rate_hz, double duration,
                     LogSink* sink = nullptr) {
  ControllerSampling sampling;
  sampling.rate_hz = rate_hz;
  return run(controller, sampling, duration, sink);
}

double transient_gap(const ControllerParameters& c, const Positions& continuous,
                     const ControllerSampling& sampling) {
  Positions sampled;
  EXPECT_TRUE(run(c, sampling, 0.5, &sampled).ok);
  double gap = 0.0;
  for (std::size_t k = 0; k < sampled.eta.size(); ++k) {
    gap = std::max(gap, (sampled.eta[k] - continuous.eta[k]).cwiseAbs().maxCoeff());
  }
  return gap;
}

double transient_gap(const ControllerParameters& c, const Positions& continuous, double rate_hz) {
  ControllerSampling sampling;
  sampling.rate_hz = rate_hz;
  return transient_gap(c, continuous, sampling);
}

TEST(SampledSimulation, TransientApproachesTheContinuousRunAsTheRateGoesUp) {
  // Over the transient (0-0.5 s: errors of 0.2 m being corrected) the sampled run differs
  // from the continuous one by the hold, an O(T) effect: measured max gaps 1.0-4.0e-6 m at
  // 5 kHz (period = step), 2.9-4.2e-5 m at 500 Hz, 2.6-4.6e-4 m at 50 Hz.
  for (const char* name : {"antsmc", "ntsmc", "smc"}) {
    SCOPED_TRACE(name);
    const ControllerParameters c = *preset(name);
    Positions continuous;
    ASSERT_TRUE(run(c, 0.0, 0.5, &continuous).ok);
    const double at_5000 = transient_gap(c, continuous, 5000.0);
    const double at_500 = transient_gap(c, continuous, 500.0);
    const double at_50 = transient_gap(c, continuous, 50.0);
    EXPECT_LT(at_5000, 1e-5);
    EXPECT_LT(at_500, 1e-4);
    EXPECT_LT(at_50, 1e-3);
    EXPECT_LT(at_5000, at_500);
    EXPECT_LT(at_500, at_50);
  }
}

TEST(SampledSimulation, EulerSubstepsTrackLikeTheContinuousRun) {
  // The real-time configuration of docs/kernel.md: 100 Hz, 50 explicit Euler sub-steps
  // (h = 0.2 ms). Euler is first order, so over the transient it departs from the continuous
  // run (RK4 at the same h) by O(h): at 5 kHz with one sub-step per period (h = the plant's
  // step) the measured max gaps over the first 0.5 s are 1.1-2.0e-4 m, against 4e-6 m for an
  // RK4 sub-step; refining either method's sub-steps there moves the run by up to 8e-4 m,
  // because the continuous run is itself a 0.2-ms discretization of a switching system. In
  // the sliding regime it tracks like the continuous run: measured tracking RMS after 5 s
  // 0.37-1.02 x the continuous run's (15-s runs, ideal sensor), convergence times within
  // 0.16 s or earlier.
  for (const char* name : {"antsmc", "ntsmc", "smc"}) {
    SCOPED_TRACE(name);
    const ControllerParameters c = *preset(name);
    Positions transient;
    ASSERT_TRUE(run(c, 0.0, 0.5, &transient).ok);
    ControllerSampling euler;
    euler.integrator = Integrator::euler;
    euler.rate_hz = 5000.0;
    euler.substeps = 1;  // the default would be 2: even, for Euler
    EXPECT_LT(transient_gap(c, transient, euler), 5e-4);

    euler.rate_hz = 100.0;
    euler.substeps = 0;  // 50
    const SimulationResult continuous = run(c, 0.0, 15.0);
    const SimulationResult sampled = run(c, euler, 15.0);
    ASSERT_TRUE(continuous.ok && sampled.ok);
    for (int i = 0; i < kDof; ++i) {
      EXPECT_LT(sampled.metrics.tracking_rms[i], 1.25 * continuous.metrics.tracking_rms[i]) << i;
      EXPECT_LT(sampled.metrics.convergence_time[i], continuous.metrics.convergence_time[i] + 0.25)
          << i;
    }
  }
}

TEST(SampledSimulation, SteadyTrackingAtTheStepRateIsTheContinuousOnesWithinItsChattering) {
  // In the sliding regime the mm-level tracking error is set by the discretization of the sgn
  // terms (docs/model.md, section 10): holding the controller over each step instead of
  // evaluating it in every RK4 stage changes the RMS after settling by up to 18 % (measured,
  // 15-s runs), comparable to the continuous run's own change when its step is halved (10 %);
  // convergence times move by at most 0.17 s.
  for (const char* name : {"antsmc", "ntsmc", "smc"}) {
    SCOPED_TRACE(name);
    const ControllerParameters c = *preset(name);
    const SimulationResult continuous = run(c, 0.0, 15.0);
    const SimulationResult sampled = run(c, 5000.0, 15.0);
    ASSERT_TRUE(continuous.ok && sampled.ok);
    for (int i = 0; i < kDof; ++i) {
      const double reference = continuous.metrics.tracking_rms[i];
      EXPECT_NEAR(sampled.metrics.tracking_rms[i], reference, 0.25 * reference) << i;
      EXPECT_NEAR(sampled.metrics.convergence_time[i], continuous.metrics.convergence_time[i], 0.25)
          << i;
    }
  }
}

TEST(SampledSimulation, EstimatesAndHeldOutputsAreLogged) {
  // Between samples the controller states are constant and tau is held.
  struct Sink : LogSink {
    std::vector<ClosedLoopState> states;
    std::vector<Vec4> taus;
    void write(const LogRow& row) override {
      states.push_back(*row.state);
      taus.push_back(row.outputs->tau);
    }
  } sink;
  ClosedLoopParameters p;
  p.sampling.rate_hz = 100.0;  // every 10 ms; logged every 1 ms
  SimulationSettings settings;
  settings.duration = 0.1;
  settings.settling_time = 0.0;
  const SimulationResult r = simulate(ClosedLoop(p), {}, settings, &sink);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(sink.states.size(), 101u);
  for (std::size_t k = 1; k < sink.states.size(); ++k) {
    const bool sample = k % 10 == 0;
    EXPECT_EQ(sink.states[k].controller() == sink.states[k - 1].controller(), !sample) << k;
    EXPECT_EQ(sink.taus[k] == sink.taus[k - 1], !sample) << k;
  }
}

}  // namespace
}  // namespace rovsmc
