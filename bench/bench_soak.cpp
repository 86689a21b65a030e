// Soak: one 3600-s simulated run of each controller (18 million RK4 steps), the paper scenario
// otherwise. Not a timing target and not a unit test (a run takes tens of seconds): it shows
// that nothing drifts over an hour of simulated time. Counters, per controller:
//   max_abs_eta_err   largest |eta - eta_d| over t >= 10 s, any DOF [m, rad]
//   max_abs_nu        largest |nu| over the run [m/s, rad/s]
//   K_max, K_final    switching gain K_hat (ANTSMC's adaptive gain; fixed elsewhere)
//   gamma2_max, gamma2_final
//   rss_growth_kB     growth of the peak resident set during the run (0: memory flat)
// Run with: cmake --build build/release --target soak (configured with
// -DROVSMC_BUILD_BENCHMARKS=ON)
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <string>

#include "bench_common.hpp"

namespace rovsmc::bench {
namespace {

long peak_rss_kb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;  // kB on Linux
}

// Reduces every logged row to running maxima: what a soak needs, in constant memory.
class SoakMonitor final : public LogSink {
 public:
  void write(const LogRow& row) override {
    const ClosedLoopState& x = *row.state;
    if (row.t >= 10.0) {
      max_error = std::max(max_error, (x.eta() - row.outputs->reference).cwiseAbs().maxCoeff());
    }
    max_nu = std::max(max_nu, x.nu().cwiseAbs().maxCoeff());
    max_gain = std::max(max_gain, x.switching_gain().maxCoeff());
    max_gamma2 = std::max(max_gamma2, x.gamma2().maxCoeff());
  }
  double max_error = 0.0;
  double max_nu = 0.0;
  double max_gain = 0.0;
  double max_gamma2 = 0.0;
};

void BM_Soak3600s(benchmark::State& st, const std::string& controller) {
  const ClosedLoop loop(paper_loop(controller));
  SimulationSettings settings;
  settings.duration = 3600.0;
  settings.log_interval = 0.01;  // the monitor sees every 50th step
  for (auto _ : st) {
    const long rss_before = peak_rss_kb();
    SoakMonitor monitor;
    const SimulationResult r = simulate(loop, InitialConditions{}, settings, &monitor);
    if (!r.ok) st.SkipWithError("run diverged");
    st.counters["max_abs_eta_err"] = monitor.max_error;
    st.counters["max_abs_nu"] = monitor.max_nu;
    st.counters["K_max"] = monitor.max_gain;
    st.counters["K_final"] = r.final_state.switching_gain().maxCoeff();
    st.counters["gamma2_max"] = monitor.max_gamma2;
    st.counters["gamma2_final"] = r.final_state.gamma2().maxCoeff();
    st.counters["rss_growth_kB"] = static_cast<double>(peak_rss_kb() - rss_before);
  }
}

BENCHMARK_CAPTURE(BM_Soak3600s, antsmc, std::string("antsmc"))
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_Soak3600s, ntsmc, std::string("ntsmc"))
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_Soak3600s, smc, std::string("smc"))->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace rovsmc::bench
