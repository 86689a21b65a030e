// Facts about a closed loop's configuration that a body of its right-hand side is compiled for.
//
// Every switch of the controller (the law's exponents, a boundary layer, open loop, the
// allocation method, the thruster count, which gains adapt) is a run-time value: RunTime, the
// default of every template below, reads each one where it is used, and covers every
// configuration. In the paper's runs those switches cost about a tenth of each RK4 stage, so
// simulate() evaluates the paper's three presets, on its five thrusters and on the BlueROV2
// Heavy's eight, with a body compiled for each, Known<...> (src/simulation_loop.hpp): the same
// operations in the same order on the same values, so the same bits (a test runs both),
// without the switches and with the constants folded in.
#pragma once

namespace rovsmc {

/// The body of the control law (ControlLaw::form): the paper's three presets with their
/// exponents compiled in (Table II: alpha = 9/7 and phi = 3/7; NTSMC and SMC without the power
/// term; SMC with alpha = 1), or general (the exponents read at run time).
enum class LawForm : unsigned char { general, antsmc, ntsmc, smc };

/// Nothing known at compile time: every switch read at run time.
struct RunTime {
  static constexpr bool kKnown = false;
  static constexpr LawForm kForm = LawForm::general;
  static constexpr int kThrusters = 0;  ///< 0: Thrusters::count() at run time
  /// Whether K and gamma2 adapt (GainLaw::derivative): -1 at run time, else 0 or 1.
  static constexpr int kAdaptiveGain = -1;
  static constexpr int kAdaptiveGamma2 = -1;
};

/// A closed-loop controller (not open loop) with clamp(B+ tau) allocation, no boundary layer
/// (sgn(s) on every DOF), the law's form `Form`, `Thrusters` thrusters, and the switching gain
/// K and the observer gain gamma2 adapted or fixed as stated. ClosedLoop::satisfies checks a
/// loop against it.
template <LawForm Form, int Thrusters, bool AdaptiveGain, bool AdaptiveGamma2>
struct Known {
  static constexpr bool kKnown = true;
  static constexpr LawForm kForm = Form;
  static constexpr int kThrusters = Thrusters;
  static constexpr int kAdaptiveGain = AdaptiveGain ? 1 : 0;
  static constexpr int kAdaptiveGamma2 = AdaptiveGamma2 ? 1 : 0;
};

}  // namespace rovsmc
