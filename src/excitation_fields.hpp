// The keys of one excitation of an open-loop controller (excitation.hpp; docs/identification.md),
// internal (not installed): the schema of scenario_fields.hpp for the entries of
// controllers.NAME.excitation, which the reader (scenario_read_controllers.cpp), the writer and
// key table (scenario_writer.cpp) and the relations (scenario_relations.cpp) visit.
#pragma once

#include <cmath>

#include "rovsmc/excitation.hpp"
#include "scenario_fields.hpp"

namespace rovsmc::detail {

// One excitation of an open-loop controller (excitation.hpp; docs/identification.md): on a DOF
// (`channel`) or on a thruster (`thruster`). The keys of a waveform with a band (low_hz,
// high_hz), of the multisine (components) and of the PRBS (seed) are visited only for those, and
// channel or thruster only for its kind, unless the archive lists every key
// (`every_excitation_key`: the key table, the reader's "a key of" message).
inline constexpr Rule kExcitationSignalName{[](double) { return true; },
                                            names_text<kExcitationSignals>};
inline constexpr Rule kDofName{[](double) { return true; }, names_text<kDofNames>};
inline constexpr Rule kThrusterNumber{
    [](double v) { return v >= 1.0 && v <= kMaxThrusters && v == std::floor(v); },
    "an integer 1 <= {} <= 12 (the thruster's place in the layout, 1-based)"};
inline constexpr Rule kComponentCount{
    [](double v) { return v >= 1.0 && v <= kMaxMultisineComponents && v == std::floor(v); },
    "an integer 1 <= {} <= 64"};
inline constexpr Field kExcitationSignalField{"signal", "", kExcitationSignalName,
                                              "the waveform (required; excitation.hpp)"};
inline constexpr Field kExcitationChannel{
    "channel", "", kDofName, "the DOF of tau it is added to (allocated); or thruster, not both"};
inline constexpr Field kExcitationThruster{
    "thruster", "", kThrusterNumber,
    "the thruster whose command it is added to (1..N, the layout's order); or channel"};
inline constexpr Field kExcitationAmplitude{
    "amplitude", "N, N m", kAnyFinite, "A (required; multisine: the RMS of a sine of amplitude A)"};
inline constexpr Field kExcitationStart{"start_time", "s", kNonNegative,
                                        "the signal starts then (zero before)"};
inline constexpr Field kExcitationDuration{"duration", "s", kPositive,
                                           "(required) and lasts this long (zero after)"};
inline constexpr Field kExcitationLow{"low_hz", "Hz", kPositive,
                                      "chirp: start frequency; prbs: repeats no sooner than "
                                      "1 / low_hz; multisine: the lowest component"};
inline constexpr Field kExcitationHigh{"high_hz", "Hz", kPositive,
                                       "chirp: end frequency; prbs: its 3-dB bandwidth; "
                                       "multisine: the highest component"};
inline constexpr Field kExcitationComponents{"components", "", kComponentCount,
                                             "multisine: the number of sines"};
inline constexpr Field kExcitationSeed{"seed", "", kSeed, "prbs: the register's starting shift"};

template <class A>
constexpr bool every_excitation_key = requires {
  A::kEveryExcitationKey;
};

template <class A, either<ExcitationParameters> E>
void fields(A& a, E& e) {
  constexpr bool every = every_excitation_key<A>;
  a.choice(kExcitationSignalField, e.signal);
  if (every || e.thruster == 0) a.choice(kExcitationChannel, e.channel);
  if (every || e.thruster > 0) a.count(kExcitationThruster, e.thruster);
  a.number(kExcitationAmplitude, e.amplitude);
  a.number(kExcitationStart, e.start_time);
  a.number(kExcitationDuration, e.duration);
  if (every || has_band(e.signal)) {
    a.number(kExcitationLow, e.low_hz);
    a.number(kExcitationHigh, e.high_hz);
  }
  if (every || e.signal == ExcitationSignal::multisine)
    a.count(kExcitationComponents, e.components);
  if (every || e.signal == ExcitationSignal::prbs) a.integer(kExcitationSeed, e.seed);
}

}  // namespace rovsmc::detail
