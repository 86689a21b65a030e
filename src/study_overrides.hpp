// A study's overrides applied to its base scenario, internal (not installed): typed on the
// scenario read at load when every value is a number (set_numbers), else as text, with the
// reader's messages (study_overrides.cpp). Shared by the study file's reader (study_spec.cpp)
// and the samples (study_samples.cpp).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rovsmc/scenario.hpp"
#include "rovsmc/study.hpp"

namespace rovsmc::detail {

/// "[v0,v1,...]", each value as format_double writes it.
std::string list_text(const std::vector<double>& values);

/// The base scenario with the study's `set` and then `extra` (KEY=VALUE) applied as text.
Scenario resolve(const Study& study, const std::vector<std::string>& extra);

/// The doubles a value's text gives when it is plain numbers: "0.25" or "[1,2,3,4]"; else empty.
std::vector<double> numbers_of(std::string_view text);

/// The base with the doubles `numbers[k]` set at the key of `overrides[k]` (KEY=VALUE), typed;
/// null when the text path must give the value or the message.
std::optional<Scenario> typed_scenario(const Study& study,
                                       const std::vector<std::string>& overrides,
                                       const std::vector<std::vector<double>>& numbers);

/// A distribution whose draws are factors of the base value.
inline bool is_scale(Distribution::Kind k) {
  return k == Distribution::Kind::kScaleUniform || k == Distribution::Kind::kScaleNormal;
}

}  // namespace rovsmc::detail
