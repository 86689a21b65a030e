// The presets' names (presets.hpp): a scenario's `preset`, the kernel's and the C API's, the
// controllers a scenario runs by default and the names of the law's compiled bodies
// (compiled_configuration.hpp). Declared once here, below every header that names them.
#pragma once

#include <array>

#include "rovsmc/composition.hpp"
#include "rovsmc/names.hpp"

namespace rovsmc {

/// A preset: the paper's three observer-controller pairs (Table II), ArduSub's PID baseline and
/// the open loop.
enum class PresetId : unsigned char { antsmc, ntsmc, smc, pid, open_loop };

inline constexpr std::array<Named<PresetId>, 5> kPresetNames{{
    {"antsmc", PresetId::antsmc},
    {"ntsmc", PresetId::ntsmc},
    {"smc", PresetId::smc},
    {name_of(kLawTypes, LawType::pid), PresetId::pid},  // the law it runs
    {"open_loop", PresetId::open_loop},
}};

/// The paper's controllers, in its order: the set a scenario runs when it names none, and what
/// `rovsmc paper` needs.
inline constexpr std::array<PresetId, 3> kPaperPresets{PresetId::antsmc, PresetId::ntsmc,
                                                       PresetId::smc};

/// The preset's name.
constexpr const char* name(PresetId id) {
  return name_of(kPresetNames, id);
}

}  // namespace rovsmc
