// Shared set-up of the benchmarks: the paper's closed loop per controller and a state from the
// middle of a run, so that every branch (sgn, saturation, powers) sees realistic values.
#pragma once

#include <string>

#include "rovsmc/closed_loop.hpp"
#include "rovsmc/presets.hpp"
#include "rovsmc/simulation.hpp"

namespace rovsmc::bench {

/// Section IV's loop (Table I plant, paper reference and disturbance) with one preset.
inline ClosedLoopParameters paper_loop(const std::string& controller) {
  ClosedLoopParameters p;
  p.controller = *preset(controller);
  return p;
}

/// The state after `seconds` of the paper run, and the time it was reached.
struct MidRun {
  ClosedLoopState state;
  double time = 0.0;
};

inline MidRun mid_run_state(const ClosedLoop& loop, double seconds = 5.0) {
  SimulationSettings settings;
  settings.duration = seconds;
  settings.settling_time = 0.0;
  const SimulationResult r = simulate(loop, InitialConditions{}, settings, nullptr);
  return {r.final_state, r.final_time};
}

}  // namespace rovsmc::bench
