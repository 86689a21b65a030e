// A study's samples: the draws (the generator is in random.hpp), the grid of the sweep keys,
// each sample's values and overrides (draw_sample), and the columns they fill.
#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "rovsmc/csv_log.hpp"
#include "rovsmc/metrics.hpp"
#include "rovsmc/random.hpp"
#include "rovsmc/study.hpp"
#include "rovsmc/thrusters.hpp"
#include "study_overrides.hpp"

namespace rovsmc {

namespace {

using namespace detail;

}  // namespace

// ---------------------------------------------------------------------------------------------
// Draws (the generator is in random.hpp).

double draw(const Distribution& d, std::uint64_t seed, std::uint64_t sample, std::uint64_t key,
            std::uint64_t stream) {
  const std::uint64_t base = stream << 40;
  switch (d.kind) {
    case Distribution::Kind::kUniform:
    case Distribution::Kind::kScaleUniform: {
      const double u = counter_uniform(seed, sample, key, base);
      return d.lo + (d.hi - d.lo) * u;
    }
    case Distribution::Kind::kChoice: {
      const double u = counter_uniform(seed, sample, key, base);
      const auto n = d.choices.size();
      return static_cast<double>(
          std::min(static_cast<std::size_t>(u * static_cast<double>(n)), n - 1));
    }
    case Distribution::Kind::kNormal:
    case Distribution::Kind::kScaleNormal:
      // Box-Muller, cosine branch only, one pair of counter values per attempt.
      for (std::uint64_t attempt = 0; attempt < (1u << 20); ++attempt) {
        const double z = counter_normal(seed, sample, key, base + 2 * attempt);
        const double x = d.mean + d.std * z;
        if (x >= d.min && x <= d.max) return x;
      }
      throw StudyError("normal draw: no value in [min, max] after 2^20 attempts");
  }
  return 0.0;
}

// ---------------------------------------------------------------------------------------------
// Study.

std::int64_t Study::grid_size() const {
  std::int64_t n = 1;
  for (const SweepKey& s : sweep) n *= static_cast<std::int64_t>(s.values.size());
  return n;
}

std::int64_t Study::total_samples() const {
  return samples * grid_size();
}

int Study::thruster_columns() const {
  std::size_t n = layouts.empty() ? resolved_layout(base.loop.thrusters).size() : 0;
  for (const StudyLayout& l : layouts) n = std::max(n, l.thrusters.size());
  return static_cast<int>(n);
}

std::vector<std::string> Study::value_columns() const {
  std::vector<std::string> columns;
  for (const SweepKey& s : sweep) columns.push_back(s.key);
  for (const VaryKey& v : vary) {
    const std::string name = is_scale(v.distribution.kind) ? v.key + "_scale" : v.key;
    if (v.per_dof) {
      for (std::string_view d : kPositionAxes) columns.push_back(name + "_" + std::string(d));
    } else {
      columns.push_back(name);
    }
  }
  return columns;
}

StudyValue study_value(std::string text) {
  StudyValue value;
  if (const std::vector<double> numbers = numbers_of(text);
      numbers.size() == 1 && text.front() != '[') {
    value.number = numbers[0];
  }
  value.text = std::move(text);
  return value;
}

Sample draw_sample(const Study& study, std::int64_t index) {
  Sample s;
  s.index = index;
  // Grid point: index / samples, row-major over the sweep keys (last key fastest).
  std::int64_t point = index / study.samples;
  std::vector<std::size_t> grid(study.sweep.size());
  for (std::size_t k = study.sweep.size(); k-- > 0;) {
    const auto n = static_cast<std::int64_t>(study.sweep[k].values.size());
    grid[k] = static_cast<std::size_t>(point % n);
    point /= n;
  }
  for (std::size_t k = 0; k < study.sweep.size(); ++k) {
    const std::string& value = study.sweep[k].values[grid[k]];
    s.values.push_back(study_value(value));
    s.overrides.push_back(study.sweep[k].key + "=" + value);
    s.numbers.push_back(numbers_of(value));
  }
  const auto u = static_cast<std::uint64_t>(index);
  for (std::size_t k = 0; k < study.vary.size(); ++k) {
    const VaryKey& v = study.vary[k];
    const Distribution& d = v.distribution;
    const int draws = v.per_dof ? 4 : 1;
    std::vector<double> x(static_cast<std::size_t>(draws));
    for (int j = 0; j < draws; ++j) x[j] = draw(d, study.seed, u, k, static_cast<std::uint64_t>(j));
    if (d.kind == Distribution::Kind::kChoice) {
      std::string list = "[";
      for (int j = 0; j < draws; ++j) {
        const std::string& c = d.choices[static_cast<std::size_t>(x[j])];
        s.values.push_back(study_value(c));
        list += (j > 0 ? "," : "") + c;
      }
      const std::string value = v.per_dof ? list + "]" : s.values.back().text;
      s.overrides.push_back(v.key + "=" + value);
      s.numbers.push_back(numbers_of(value));
      continue;
    }
    for (const double xj : x) s.values.push_back({xj, format_double(xj)});
    std::vector<double> value;
    if (is_scale(d.kind)) {
      // Factor times the base: one factor for all DOF, or one per DOF.
      const std::size_t n = std::max<std::size_t>(v.base.size(), x.size());
      for (std::size_t j = 0; j < n; ++j) {
        value.push_back(v.base[v.base.size() == 1 ? 0 : j] * x[x.size() == 1 ? 0 : j]);
      }
    } else {
      value = x;
    }
    s.overrides.push_back(v.key + "=" +
                          (value.size() == 1 ? format_double(value[0]) : list_text(value)));
    s.numbers.push_back(std::move(value));  // the doubles the text reads back as
  }
  return s;
}

}  // namespace rovsmc
