// Checks bench/calibration/hand_loop.cpp against the library: for each of the paper's three
// controllers, the final state of the hand-written 50-s run and of rovsmc::simulate on the
// paper's scenario must agree within a tolerance, so that the calibration program measures the
// same work on every machine it is built on (docs/performance.md, "What this machine can do").
// Exit status 0 when all three agree, 1 otherwise; the differences are printed.
//
// The two are not the same bits: the library takes the time signals by angle addition
// (StageTimeSignals) where the hand loop calls sin and cos at every stage time, and the hand
// loop orders some sums differently. Measured on an AMD EPYC (x86-64-v3, GCC 12, commit of this
// check): the largest position difference relative to max(1e-3, |eta|) was 3.7e-13 (ANTSMC),
// 1.1e-13 (NTSMC), 1.2e-13 (SMC), every state within 1.1e-15 relative to max(1, |x|). A real
// change of the math is orders of magnitude larger: k1 = 0.99 instead of 1 (ANTSMC) moves the
// final heading by 1.5e-2 relative. The tolerance, 1e-10, lies between the two.
#define REF_NO_MAIN
#include "calibration/hand_loop.cpp"  // NOLINT(bugprone-suspicious-include): one program

#include <cstdio>

#include "rovsmc/presets.hpp"
#include "rovsmc/simulation.hpp"

int main() {
  constexpr double kTolerance = 1e-10;
  bool ok = true;
  for (const char* name : {"antsmc", "ntsmc", "smc"}) {
    rovsmc::ClosedLoopParameters parameters;
    parameters.controller = *rovsmc::preset(name);
    const rovsmc::ClosedLoop loop(parameters);
    const rovsmc::SimulationSettings settings;  // the paper's 50 s at h = 0.0002 s
    const rovsmc::SimulationResult library = rovsmc::simulate(loop, {}, settings);

    const ref::Params p = ref::make_params(ref::controller_named(name));
    const ref::State hand = ref::run_mode(p, ref::mode_of(name), settings.steps());
    double x[rovsmc::kStateSize];
    ref::to_project_order(hand, x);

    double positions = 0.0;  // eta and eta_hat, relative to max(1e-3, |value|)
    double all = 0.0;        // every state, relative to max(1, |value|)
    for (int i = 0; i < rovsmc::kStateSize; ++i) {
      const double a = library.final_state.x[i];
      const double d = std::abs(x[i] - a);
      const bool position = i < 4 || (i >= rovsmc::ClosedLoopState::kEtaHat &&
                                      i < rovsmc::ClosedLoopState::kEtaHat + 4);
      if (position) positions = std::max(positions, d / std::max(1e-3, std::abs(a)));
      all = std::max(all, d / std::max(1.0, std::abs(a)));
    }
    const bool pass = library.ok && positions <= kTolerance && all <= kTolerance;
    std::printf("%-6s positions %.2g, all states %.2g (tolerance %.0e): %s\n", name, positions, all,
                kTolerance, pass ? "ok" : "FAILED");
    ok = ok && pass;
  }
  return ok ? 0 : 1;
}
