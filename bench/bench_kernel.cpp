// One update of the sampled-data controller kernel (sampled_controller.hpp) at 100 Hz: N sub-steps
// of the observer and gain laws (4 N evaluations with RK4, N with explicit Euler) plus one
// evaluation of the law and the allocation. Measured numbers in docs/kernel.md.
#include <benchmark/benchmark.h>

#include <string>

#include "rovsmc/presets.hpp"
#include "rovsmc/sampled_controller.hpp"
#include "rovsmc/signals.hpp"

namespace {

using namespace rovsmc;

// Args: controller (0 antsmc, 1 ntsmc, 2 smc), sub-steps per update, integrator (0 rk4,
// 1 euler).
void BM_KernelUpdate(benchmark::State& state) {
  static const char* const kNames[] = {"antsmc", "ntsmc", "smc"};
  SampledControllerParameters p;
  p.controller = *preset(kNames[state.range(0)]);
  p.substeps = static_cast<int>(state.range(1));
  p.integrator = state.range(2) == 1 ? Integrator::euler : Integrator::rk4;
  p.period = 0.01;
  SampledController kernel(p);
  kernel.reset(Vec4::Zero(), Vec4::Constant(-0.2));
  const SineSignal reference(uniform_sine(0.1, 0.05));
  // Warm up into the sliding regime so that every branch sees realistic values.
  Vec4 y = Vec4::Constant(-0.2);
  for (int k = 0; k < 300; ++k) {
    const double t = 0.01 * k;
    kernel.update(t, y, reference.sample(t));
    y = 0.9 * y + 0.1 * reference.sample(t).value;
  }
  const SignalSample r = reference.sample(3.0);
  double t = 3.0;
  for (auto _ : state) {
    t += 0.01;
    const SampledControllerResult& out = kernel.update(t, y, r);
    benchmark::DoNotOptimize(out.command.data());
  }
  state.SetLabel(std::string(kNames[state.range(0)]) + ", " + std::to_string(state.range(1)) + " " +
                 name(p.integrator) + " sub-steps");
}
BENCHMARK(BM_KernelUpdate)
    ->ArgsProduct({{0, 1, 2}, {2, 10, 20, 50, 200}, {0, 1}})
    ->Unit(benchmark::kNanosecond);

}  // namespace
