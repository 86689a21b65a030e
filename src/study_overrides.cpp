// A study's overrides applied to its base scenario (study_overrides.hpp): typed on the
// scenario read at load (set_numbers, no text read), else as text; with_set() and
// sample_scenario().
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rovsmc/csv_log.hpp"
#include "rovsmc/scenario.hpp"
#include "rovsmc/study.hpp"
#include "scenario_files.hpp"
#include "scenario_tree.hpp"
#include "study_overrides.hpp"

namespace rovsmc {

namespace {

using namespace detail;

// The base with the doubles `numbers[k]` set at the key of `overrides[k]` (KEY=VALUE), typed:
// a copy of the scenario read at load, no text read. Null when a key takes its value only as
// text (set_numbers) or when a value or relation is refused: the text path then gives the
// reader's message, in the reader's order of keys.
std::optional<ResolvedScenario> typed_resolved(const Study& study,
                                               const std::vector<std::string>& overrides,
                                               const std::vector<std::vector<double>>& numbers) {
  // A study whose `set` was changed after load (the tuner's) without with_set(): text.
  if (!study.resolved || study.resolved->overrides != study.set) return std::nullopt;
  ResolvedScenario r = *study.resolved;
  try {
    for (std::size_t k = 0; k < overrides.size(); ++k) {
      const std::string& o = overrides[k];
      const std::string_view key = std::string_view(o).substr(0, o.find('='));
      if (numbers[k].empty() || set_numbers(r, key, numbers[k], o) != SetResult::kSet) {
        return std::nullopt;
      }
    }
    check_relations(r);
  } catch (const ScenarioError&) {
    return std::nullopt;
  }
  return r;
}

}  // namespace

std::string detail::list_text(const std::vector<double>& values) {
  std::string s = "[";
  for (std::size_t j = 0; j < values.size(); ++j) {
    if (j > 0) s += ",";
    s += format_double(values[j]);
  }
  return s + "]";
}

Scenario detail::resolve(const Study& study, const std::vector<std::string>& extra) {
  std::vector<std::string> overrides = study.set;
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return study.base_file.empty()
             ? default_scenario_with(overrides, study.limits)
             : parse_scenario(study.base_text, study.base_file, overrides, study.limits);
}

// The doubles a value's text gives when it is plain numbers: "0.25" or "[1,2,3,4]" (digits,
// sign, point and exponent only: anything YAML could read otherwise, a fraction, a name, stays
// text); else empty.
std::vector<double> detail::numbers_of(std::string_view text) {
  const auto plain = [](std::string_view t) {
    return !t.empty() && t.find_first_not_of("0123456789+-.eE") == std::string_view::npos;
  };
  const bool list = text.size() >= 2 && text.front() == '[' && text.back() == ']';
  if (list) text = text.substr(1, text.size() - 2);
  std::vector<double> out;
  for (std::size_t start = 0;;) {
    const std::size_t comma = list ? text.find(',', start) : std::string_view::npos;
    const std::string_view item = text.substr(start, comma == text.npos ? comma : comma - start);
    double v = 0.0;
    if (!plain(item) || parse_number(item, v) != NumberStatus::kOk) return {};
    out.push_back(v);
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

std::optional<Scenario> detail::typed_scenario(const Study& study,
                                               const std::vector<std::string>& overrides,
                                               const std::vector<std::vector<double>>& numbers) {
  std::optional<ResolvedScenario> r = typed_resolved(study, overrides, numbers);
  if (!r) return std::nullopt;
  return std::move(r->scenario);
}

Study with_set(const Study& study, const std::vector<std::string>& overrides,
               const std::vector<std::vector<double>>& numbers) {
  Study out = study;
  out.set.insert(out.set.end(), overrides.begin(), overrides.end());
  out.resolved = nullptr;
  if (numbers.size() == overrides.size()) {
    if (std::optional<ResolvedScenario> r = typed_resolved(study, overrides, numbers)) {
      r->overrides = out.set;
      out.resolved = std::make_shared<const ResolvedScenario>(std::move(*r));
    }
  }
  return out;
}

Scenario sample_scenario(const Study& study, const Sample& sample) {
  if (sample.numbers.size() == sample.overrides.size()) {
    if (std::optional<Scenario> typed = typed_scenario(study, sample.overrides, sample.numbers)) {
      return std::move(*typed);
    }
  }
  return resolve(study, sample.overrides);
}

}  // namespace rovsmc
