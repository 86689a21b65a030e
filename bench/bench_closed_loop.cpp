// The simulation core: one evaluation of the closed loop's right-hand side, one RK4 step, and
// a full 50-s paper run per controller, without logging and with CSV logging to a file.
#include <benchmark/benchmark.h>

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <string>

#include "bench_common.hpp"
#include "rovsmc/csv_log.hpp"
#include "rovsmc/rk4.hpp"

namespace rovsmc::bench {
namespace {

constexpr double kStep = 0.0002;  // Section IV's RK4 step [s]

// dx/dt at a mid-run state; t advances by one step per call, as in a run.
void BM_RightHandSide(benchmark::State& st, const std::string& controller) {
  const ClosedLoop loop(paper_loop(controller));
  const MidRun mid = mid_run_state(loop);
  ClosedLoopState dx;
  ClosedLoopOutputs out;
  double t = mid.time;
  for (auto _ : st) {
    loop.derivative(t, mid.state, dx, out);
    benchmark::DoNotOptimize(dx);
    benchmark::DoNotOptimize(out);
    t += kStep;
  }
  st.SetItemsProcessed(st.iterations());
}

// One classical RK4 step (four right-hand sides), carrying the state forward.
void BM_Rk4Step(benchmark::State& st, const std::string& controller) {
  const ClosedLoop loop(paper_loop(controller));
  const MidRun mid = mid_run_state(loop);
  ClosedLoopState x = mid.state;
  ClosedLoopState k1, k2, k3, k4, scratch;
  ClosedLoopOutputs out;
  const auto rhs = [&](double t, const ClosedLoopState& s, ClosedLoopState& r) {
    loop.derivative(t, s, r, out);
  };
  double t = mid.time;
  for (auto _ : st) {
    rk4_step(rhs, t, kStep, x, k1, k2, k3, k4, scratch);
    benchmark::DoNotOptimize(x);
    t += kStep;
  }
  st.SetItemsProcessed(st.iterations());
}

// Per-RK4-step cost of a whole run as a counter: seconds per step, printed with an SI prefix
// ("381n" is 381 ns per step).
void set_step_counters(benchmark::State& st, const SimulationSettings& settings) {
  const double steps = static_cast<double>(settings.steps());
  st.counters["time_per_step"] = benchmark::Counter(
      steps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  st.counters["steps"] = steps;
}

// A 50-s paper run (250,000 steps), metrics on every step, no log sink.
void BM_Run50sNoLog(benchmark::State& st, const std::string& controller) {
  const ClosedLoop loop(paper_loop(controller));
  const SimulationSettings settings;  // Section IV: 50 s, h = 0.0002 s
  for (auto _ : st) {
    SimulationResult r = simulate(loop, InitialConditions{}, settings, nullptr);
    benchmark::DoNotOptimize(r);
    if (!r.ok) st.SkipWithError("run diverged");
  }
  set_step_counters(st, settings);
}

// The same run streaming the CSV at 1 kHz to a temporary file (what `rovsmc run` does).
void BM_Run50sCsv(benchmark::State& st, const std::string& controller) {
  const ClosedLoop loop(paper_loop(controller));
  const SimulationSettings settings;
  const std::string path =
      (std::filesystem::temp_directory_path() /
       ("rovsmc_bench_" + std::to_string(static_cast<long>(::getpid())) + ".csv"))
          .string();
  for (auto _ : st) {
    CsvLog log(path);
    SimulationResult r = simulate(loop, InitialConditions{}, settings, &log);
    log.commit();
    benchmark::DoNotOptimize(r);
    if (!r.ok) st.SkipWithError("run diverged");
  }
  std::remove(path.c_str());
  set_step_counters(st, settings);
  st.counters["rows"] = static_cast<double>(settings.steps() / settings.log_every() + 1);
}

// Process CPU time is the default measure (robust on a shared machine); wall time is the other
// column. On an idle machine the two agree for these single-threaded loops.
#define ROVSMC_PER_CONTROLLER(bm, unit)                             \
  BENCHMARK_CAPTURE(bm, antsmc, std::string("antsmc"))->Unit(unit); \
  BENCHMARK_CAPTURE(bm, ntsmc, std::string("ntsmc"))->Unit(unit);   \
  BENCHMARK_CAPTURE(bm, smc, std::string("smc"))->Unit(unit)

ROVSMC_PER_CONTROLLER(BM_RightHandSide, benchmark::kNanosecond);
ROVSMC_PER_CONTROLLER(BM_Rk4Step, benchmark::kNanosecond);
ROVSMC_PER_CONTROLLER(BM_Run50sNoLog, benchmark::kMillisecond);
ROVSMC_PER_CONTROLLER(BM_Run50sCsv, benchmark::kMillisecond);

}  // namespace
}  // namespace rovsmc::bench
