// The study file reader's parts that another file format reuses (the tuning file of
// `rovsmc tune`, src/tune_spec.cpp): the base scenario and fixed overrides, the `vary` map of
// draws, and a scenario key found in the base with its numeric value. Internal, not installed.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "rovsmc/study.hpp"
#include "scenario_tree.hpp"

namespace rovsmc::detail {

/// A key path of the base scenario (as for --set), found through the field lists
/// (study_key_lookup.cpp).
struct KeyLookup {
  std::string why;           ///< empty when found, else why not (with a did-you-mean)
  std::vector<double> base;  ///< 1 or 4 numbers (per DOF); empty when not numeric
};
KeyLookup lookup(const Scenario& base, const std::string& key);

/// Reads `base:` and `set:` of a study-like file's top map into study.base_file, base_text, set
/// and base (resolved); a relative base is relative to `directory`. Throws ScenarioError whose
/// message names `source`, the line and the key.
void read_base_and_set(const Tree& root, std::string_view source, const std::string& directory,
                       Study& study);

/// Reads a `vary` map (the study file's draw syntax, docs/studies.md) at `path` (for messages,
/// e.g. "samples.vary") into study.vary, checked against study.base. Throws ScenarioError.
void read_vary(const Tree& node, std::string_view source, const std::string& path, Study& study);

}  // namespace rovsmc::detail
