// The integration loop is real-time safe: no heap allocation in the right-hand side, in an RK4
// step, in a sensor step, in an estimator step (Levant, Kalman), anywhere in a metrics-only
// simulation, or in a simulation streaming its CSV. Checked with a counting global operator new
// that counts on the thread that asked for it (CsvLog's writer thread formats and writes beside the
// loop; it is not the integration loop).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <new>
#include <string>

#include "layouts.hpp"
#include "rovsmc/ardusub_pid.hpp"
#include "rovsmc/closed_loop.hpp"
#include "rovsmc/csv_log.hpp"
#include "rovsmc/kalman_estimator.hpp"
#include "rovsmc/levant_differentiator.hpp"
#include "rovsmc/plant.hpp"
#include "rovsmc/plugin_controller.hpp"
#include "rovsmc/rk4.hpp"
#include "rovsmc/rovsmc_c.h"
#include "rovsmc/sampled_controller.hpp"
#include "rovsmc/scenario.hpp"
#include "rovsmc/sensor.hpp"
#include "rovsmc/simulation.hpp"

// The replacement operator delete below frees what the replacement operator new mallocs; GCC
// sees the free() inlined into gtest's `delete test` and reports a mismatch it cannot see is
// paired (-Wmismatched-new-delete, at -O2 under the sanitizers).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace {
std::atomic<long> g_allocations{0};
thread_local bool g_counting = false;  // on this thread only
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting) g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace rovsmc {
namespace {

class AllocationCounter {
 public:
  AllocationCounter() {
    g_allocations = 0;
    g_counting = true;
  }
  ~AllocationCounter() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

ClosedLoopParameters paper_loop(const ControllerParameters& controller) {
  ClosedLoopParameters p;  // Section IV's reference and disturbance
  p.controller = controller;
  return p;
}

TEST(RealTime, CounterSeesAllocations) {
  // The check itself can fail: an allocation inside the window is counted.
  AllocationCounter counter;
  int* volatile p = new int(3);  // volatile: the new/delete pair may not be elided
  delete p;
  EXPECT_EQ(counter.count(), 1);
}

TEST(RealTime, SensorStepDoesNotAllocate) {
  SensorParameters p;  // every stage of the model on: noise, bias, quantization, rate, latency
  p.noise_std = Vec4(0.01, 0.01, 0.005, 0.002);
  p.bias = Vec4::Constant(0.02);
  p.quantization = Vec4::Constant(0.001);
  p.rate_hz = 50;
  p.latency = 0.1;
  PositionSensor sensor(p, 2e-4);
  double sum = 0.0;
  AllocationCounter counter;
  for (std::int64_t k = 0; k < 100000; ++k) {
    sensor.step(k, Vec4::Constant(1e-5 * static_cast<double>(k)));
    sum += sensor.measurement().sum();
  }
  sensor.reset();
  sensor.step(0, Vec4::Zero());
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(RealTime, EstimatorStepsDoNotAllocate) {
  const LevantDifferentiator levant{LevantParameters{}};
  const KalmanEstimator kalman(VehicleModel(scaled(VehicleParameters{}, 0.8)), KalmanParameters{});
  LevantState z = LevantDifferentiator::initial_state(Vec4::Zero());
  KalmanState x = kalman.initial_state(Vec4::Zero());
  LevantState rate;
  double sum = 0.0;
  AllocationCounter counter;
  for (int k = 0; k < 10000; ++k) {
    const double t = 1e-3 * k;
    const Vec4 y = Vec4::Constant(0.1 * std::sin(t));
    levant.step(z, y, 1e-3);
    levant.derivative(z, y, rate);
    kalman.step(x, y, Vec4::Constant(1.0), std::cos(y[3]), std::sin(y[3]));
    sum += LevantDifferentiator::body_velocity(z, 1.0, 0.0).sum() + x.nu_hat().sum();
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(RealTime, PlantStepDoesNotAllocate) {
  // The plant alone (plant.hpp), on the paper's five thrusters and on a layout of eight.
  ClosedLoopParameters heavy;
  heavy.thrusters = test::bluerov2_heavy();
  for (const ClosedLoopParameters& p : {ClosedLoopParameters{}, heavy}) {
    Plant plant(p, InitialConditions{}, 2e-4);
    const ThrustVector command = ThrustVector::Constant(0.5);
    AllocationCounter counter;
    plant.steps(command, 1000);
    plant.reset();
    plant.step(command);
    EXPECT_EQ(counter.count(), 0);
    EXPECT_TRUE(std::isfinite(plant.state().nu().sum()));
  }
}

TEST(RealTime, ArduSubPidUpdateDoesNotAllocate) {
  // Sane steps, every input bad (the fail-safe's replacements) and a corrupt state (its reset).
  ArduSubPidParameters p;
  p.full_scale_positive = Vec4(40.0, 40.0, 30.0, 5.0);
  p.full_scale_negative = Vec4(30.0, 40.0, 30.0, 5.0);
  ArduSubPidState state = ardusub_pid_reset();
  ArduSubPidInputs in;
  in.reference.value = Vec4(0.3, -0.2, 0.5, 0.4);
  double sum = 0.0;
  AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    in.measured_eta = Vec4::Constant(1e-4 * k);
    sum += ardusub_pid_update(p, state, in, p.period).tau.sum();
  }
  ArduSubPidInputs bad;
  bad.measured_eta.setConstant(std::numeric_limits<double>::quiet_NaN());
  bad.velocity.setConstant(std::numeric_limits<double>::infinity());
  bad.reference.value.setConstant(1e300);
  sum += ardusub_pid_update(p, state, bad, std::numeric_limits<double>::quiet_NaN()).tau.sum();
  state.yaw_rate_integrator = std::numeric_limits<double>::quiet_NaN();
  sum += ardusub_pid_update(p, state, in, p.period).tau.sum();
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(RealTime, RightHandSideAndRk4StepDoNotAllocate) {
  for (const auto& controller : {antsmc_preset(), ntsmc_preset(), smc_preset()}) {
    const ClosedLoop loop(paper_loop(controller));
    ClosedLoopState x = loop.initial_state();
    ClosedLoopState k1, k2, k3, k4, scratch, dx;
    ClosedLoopOutputs out;
    const auto rhs = [&](double t, const ClosedLoopState& s, ClosedLoopState& r) {
      loop.derivative(t, s, r, out);
    };
    AllocationCounter counter;
    loop.derivative(0.0, x, dx, out);
    for (int k = 0; k < 1000; ++k) rk4_step(rhs, k * 2e-4, 2e-4, x, k1, k2, k3, k4, scratch);
    EXPECT_EQ(counter.count(), 0);
  }
}

TEST(RealTime, MetricsOnlySimulationDoesNotAllocate) {
  const ClosedLoop loop(paper_loop(antsmc_preset()));
  SimulationSettings settings;
  settings.duration = 2.0;
  settings.settling_time = 1.0;
  AllocationCounter counter;
  const SimulationResult result = simulate(loop, {}, settings, nullptr);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(result.ok);
}

// Between the log's construction and its commit, the simulation thread allocates nothing: a
// row is copied into a preallocated batch, a full batch is handed over under a mutex.
TEST(RealTime, CsvLoggedSimulationDoesNotAllocateOnTheLoopThread) {
  const ClosedLoop loop(paper_loop(antsmc_preset()));
  SimulationSettings settings;
  settings.duration = 5.0;  // 5001 rows: ten batches handed over, blocks written
  settings.settling_time = 1.0;
  const std::string path =
      (std::filesystem::temp_directory_path() / "rovsmc_realtime_csv_test.csv").string();
  CsvLog log(path);
  long allocations = 0;
  {
    AllocationCounter counter;
    const SimulationResult result = simulate(loop, {}, settings, &log);
    allocations = counter.count();
    EXPECT_TRUE(result.ok);
  }
  log.commit();
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(std::filesystem::file_size(path), 5001u * 42u);
  std::filesystem::remove(path);
}

TEST(RealTime, KernelUpdateDoesNotAllocate) {
  for (const auto& controller : {antsmc_preset(), ntsmc_preset(), smc_preset()}) {
    for (Integrator integrator : {Integrator::rk4, Integrator::euler}) {
      SampledControllerParameters p;
      p.controller = controller;
      p.integrator = integrator;
      SampledController kernel(p);
      const SineSignal reference(uniform_sine(0.1, 0.05));
      const SignalSample r0 = reference.sample(0.0);
      AllocationCounter counter;
      kernel.reset(Vec4::Zero(), Vec4::Constant(-0.2));
      for (int k = 0; k < 500; ++k) {
        const double t = 0.01 * k;
        const SignalSample r = reference.sample(t);
        const SampledControllerResult& out = kernel.update(t, Vec4::Constant(-0.2 + 0.001 * k), r);
        kernel.update(t, out.eta_hat, r0.value, r0.rate, r0.acceleration);
      }
      EXPECT_EQ(counter.count(), 0) << name(integrator);
    }
  }
}

TEST(RealTime, KernelUpdateWithBadInputsDoesNotAllocate) {
  // The fail-safe paths (docs/kernel.md, "Bad inputs"): every input replaced in turn, and the
  // state and output guards (a reset to absurd values), with both allocations.
  for (AllocationMethod method : {AllocationMethod::pseudoinverse, AllocationMethod::wls}) {
    SampledControllerParameters p;
    p.thrusters.allocation.method = method;
    SampledController kernel(p);
    const SineSignal reference(uniform_sine(0.1, 0.05));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    int flagged = 0;
    AllocationCounter counter;
    kernel.reset(Vec4::Constant(1e300), Vec4::Constant(nan));
    for (int k = 0; k < 500; ++k) {
      double t = 0.01 * k;
      Vec4 y = Vec4::Constant(-0.2 + 0.001 * k);
      SignalSample r = reference.sample(t);
      switch (k % 5) {
        case 1:
          t = nan;
          break;
        case 2:
          y[k % 4] = -std::numeric_limits<double>::infinity();
          break;
        case 3:
          r.value[k % 4] = nan;
          break;
        case 4:
          r.acceleration[k % 4] = 1e300;
          break;
        default:
          break;
      }
      flagged += kernel.update(t, y, r).status.ok() ? 0 : 1;
    }
    EXPECT_EQ(counter.count(), 0);
    EXPECT_GE(flagged, 400);
  }
}

TEST(RealTime, CKernelUpdateDoesNotAllocate) {
  rovsmc_controller_config config;
  rovsmc_controller_config_init(&config);
  rovsmc_controller* c = nullptr;
  ASSERT_EQ(rovsmc_controller_create(&config, &c, nullptr, 0), ROVSMC_OK);
  const double y[4] = {-0.2, -0.2, -0.2, -0.2}, zero[4] = {0, 0, 0, 0};
  rovsmc_controller_result r;
  {
    AllocationCounter counter;
    for (int k = 0; k < 500; ++k) rovsmc_controller_update(c, 0.01 * k, y, zero, zero, zero, &r);
    EXPECT_EQ(counter.count(), 0);
  }
  rovsmc_controller_destroy(c);
}

TEST(RealTime, SampledSimulationDoesNotAllocate) {
  ClosedLoopParameters p = paper_loop(antsmc_preset());
  p.sampling.rate_hz = 100.0;
  const ClosedLoop loop(p);
  SimulationSettings settings;
  settings.duration = 2.0;
  settings.settling_time = 1.0;
  AllocationCounter counter;
  const SimulationResult result = simulate(loop, {}, settings, nullptr);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(result.ok);
}

TEST(RealTime, KernelUpdateWithEightThrustersDoesNotAllocate) {
  SampledControllerParameters p;
  p.thrusters = test::bluerov2_heavy();
  SampledController kernel(p);
  rovsmc_controller_config config;  // and the C update_n of the paper's five
  rovsmc_controller_config_init(&config);
  rovsmc_controller* c = nullptr;
  ASSERT_EQ(rovsmc_controller_create(&config, &c, nullptr, 0), ROVSMC_OK);
  const SineSignal reference(uniform_sine(0.1, 0.05));
  const double zero[4] = {0, 0, 0, 0};
  rovsmc_controller_result_n r;
  double sum = 0.0;
  {
    AllocationCounter counter;
    kernel.reset(Vec4::Zero(), Vec4::Constant(-0.2));
    for (int k = 0; k < 500; ++k) {
      const double t = 0.01 * k;
      const Vec4 y = Vec4::Constant(-0.2 + 0.001 * k);
      sum += kernel.update(t, y, reference.sample(t)).command.sum();
      rovsmc_controller_update_n(c, t, y.data(), zero, zero, zero, &r);
    }
    EXPECT_EQ(counter.count(), 0);
  }
  EXPECT_EQ(kernel.law().thrusters().count(), 8);
  EXPECT_EQ(r.thrusters, 5);
  EXPECT_TRUE(std::isfinite(sum));
  rovsmc_controller_destroy(c);
}

}  // namespace
}  // namespace rovsmc

namespace rovsmc {
namespace {

// Eight thrusters (the BlueROV2 Heavy's layout, a vehicle file): the continuous loop with its
// metrics, and the kernel's update, allocate nothing either (the layout is copied when the loop
// and the kernel are built, not while they run).
TEST(RealTime, EightThrusterLoopAndKernelDoNotAllocate) {
  const Scenario s = parse_scenario("vehicle: bluerov2_heavy\n", "heavy.yaml");
  const ClosedLoop loop(s.loop_for(*s.find("antsmc")));
  ASSERT_EQ(loop.thrusters().count(), 8);
  SimulationSettings settings = s.simulation;
  settings.duration = 2.0;
  settings.settling_time = 1.0;
  SampledControllerParameters p;
  p.nominal_vehicle = loop.nominal_model().parameters();
  p.thrusters = loop.parameters().thrusters;
  p.controller = loop.parameters().controller;
  SampledController kernel(p);
  const SineSignal reference(uniform_sine(0.1, 0.05));
  AllocationCounter counter;
  const SimulationResult result = simulate(loop, s.initial, settings, nullptr);
  kernel.reset(Vec4::Zero(), Vec4::Constant(-0.2));
  for (int k = 0; k < 500; ++k) {
    const double t = 0.01 * k;
    kernel.update(t, Vec4::Constant(-0.2 + 0.001 * k), reference.sample(t));
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(result.ok);
}

// The bounded WLS allocation (thrusters.allocation.method: wls) on the eight thrusters, with a
// reference that saturates them: the continuous loop with its metrics (a cold-started solve in
// every RK4 stage) and the kernel's update allocate
// nothing.
TEST(RealTime, WlsAllocationInTheLoopAndTheKernelDoesNotAllocate) {
  Scenario s = parse_scenario(
      "vehicle: bluerov2_heavy\nthrusters:\n  allocation: {method: wls, dof_weights: [1, 1, 10, "
      "10]}\nreference: {amplitude: [2, 2, 1, 1], frequency_hz: 0.5}\n",
      "heavy.yaml");
  const ClosedLoop loop(s.loop_for(*s.find("antsmc")));
  SimulationSettings settings = s.simulation;
  settings.duration = 1.0;
  settings.settling_time = 0.5;
  const SampledControllerParameters p = sampled_controller_parameters(
      s.loop_for({"k", antsmc_preset(), ControllerSampling{100.0}}), settings.step);
  SampledController kernel(p);
  const ClosedLoop sampled(s.loop_for({"k", antsmc_preset(), ControllerSampling{100.0}}));
  const SineSignal reference(s.loop.reference);
  long iterations = 0;
  // (A sampled simulation builds its kernel, with the layout's copy, inside simulate(): that
  // one allocates at its start, as with pseudoinverse; its loop is the kernel's update below.)
  const SimulationResult sampled_result = simulate(sampled, s.initial, settings, nullptr);
  AllocationCounter counter;
  const SimulationResult result = simulate(loop, s.initial, settings, nullptr);
  kernel.reset(Vec4::Zero(), Vec4::Constant(-0.2));
  for (int k = 0; k < 300; ++k) {
    const double t = 0.01 * k;
    iterations +=
        kernel.update(t, Vec4(3.0, -2.0, 1.0, 0.5), reference.sample(t)).allocation_iterations;
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(result.ok);
  EXPECT_TRUE(sampled_result.ok);
  EXPECT_GT(result.metrics.saturation_fraction, 0.1);
  EXPECT_GT(iterations, 300);  // the active set did work
}

TEST(RealTime, PluginUpdateDoesNotAllocate) {
  // The loader's side of an update (the plugin's own code is C: its mallocs are not counted):
  // the PD example, and a plugin whose updates fail with a message and then give NaN.
  const rovsmc_plugin_vehicle vehicle = plugin_vehicle(VehicleModel{}, 5);
  PluginController pd = PluginController::load(ROVSMC_PD_PLUGIN, {}, vehicle, 0.01);
  PluginController failing =
      PluginController::load(ROVSMC_FAULTY_PLUGIN, {{"fail_after", {50.0}}}, vehicle, 0.01);
  PluginController nan =
      PluginController::load(ROVSMC_FAULTY_PLUGIN, {{"nan_after", {50.0}}}, vehicle, 0.01);
  const SignalSample reference{Vec4(1.0, 2.0, 3.0, 0.5), Vec4::Zero(), Vec4::Zero()};
  double sum = 0.0;
  int faults = 0;
  AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    const Vec4 eta = Vec4::Constant(0.01 * k);
    for (PluginController* plugin : {&pd, &failing, &nan}) {
      const PluginResult r = plugin->update(0.01 * k, eta, reference);
      sum += r.tau.sum();
      faults += r.ok ? 0 : 1;
    }
  }
  pd.reset();
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(faults, 100);  // 50 failed and 50 NaN updates
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(RealTime, PluginEvaluateDoesNotAllocate) {
  // The loader's side of a continuous law's stage (rovsmc_plugin_evaluate): the SMC example, and
  // a plugin whose evaluations fail with a message from t = 0.5 s.
  const rovsmc_plugin_vehicle vehicle = plugin_vehicle(VehicleModel{}, 5);
  const PluginController smc =
      PluginController::load(ROVSMC_SMC_PLUGIN, {}, vehicle, 0.01, PluginUpdate::continuous);
  const PluginController failing = PluginController::load(
      ROVSMC_FAULTY_PLUGIN, {{"fault_time", {0.5}}}, vehicle, 0.01, PluginUpdate::continuous);
  ExternalLawInputs in;
  in.reference = {Vec4(1.0, 2.0, 3.0, 0.5), Vec4::Zero(), Vec4::Zero()};
  double sum = 0.0;
  int faults = 0;
  AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    in.t = 0.01 * k;
    in.eta_hat = Vec4::Constant(0.01 * k);
    for (const PluginController* plugin : {&smc, &failing}) {
      const PluginResult r = plugin->evaluate(in);
      sum += r.tau.sum();
      faults += r.ok ? 0 : 1;
    }
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(faults, 50);  // t = 0.5 .. 0.99
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace rovsmc
