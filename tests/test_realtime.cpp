// The integration loop is real-time safe: no heap allocation in the right-hand side, in an RK4
// step, or anywhere in a metrics-only simulation. Checked with a counting global operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "rovsmc/closed_loop.hpp"
#include "rovsmc/controller.hpp"
#include "rovsmc/rk4.hpp"
#include "rovsmc/rovsmc_c.h"
#include "rovsmc/simulation.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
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

TEST(RealTime, KernelUpdateDoesNotAllocate) {
  for (const auto& controller : {antsmc_preset(), ntsmc_preset(), smc_preset()}) {
    ControllerKernelParameters p;
    p.controller = controller;
    OutputFeedbackController kernel(p);
    const SineSignal reference(uniform_sine(0.1, 0.05));
    const SignalSample r0 = reference.sample(0.0);
    AllocationCounter counter;
    kernel.reset(Vec4::Zero(), Vec4::Constant(-0.2));
    for (int k = 0; k < 500; ++k) {
      const double t = 0.01 * k;
      const SignalSample r = reference.sample(t);
      const ControllerKernelResult& out = kernel.update(t, Vec4::Constant(-0.2 + 0.001 * k), r);
      kernel.update(t, out.eta_hat, r0.value, r0.rate, r0.acceleration);
    }
    EXPECT_EQ(counter.count(), 0);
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

}  // namespace
}  // namespace rovsmc
