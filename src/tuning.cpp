// What a tuning computes from its parts (tune.hpp): a metric selector's value of a run's
// metrics, an aggregate over the samples, a constraint's violation, and the tuned values as the
// columns, overrides and study of an evaluation.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "rovsmc/csv_log.hpp"
#include "rovsmc/metrics.hpp"
#include "rovsmc/study.hpp"
#include "tune.hpp"

namespace rovsmc {

namespace {}  // namespace

double MetricSelector::value(const Metrics& m) const {
  const std::span<const double> v = metric->values(m);
  switch (reduce) {
    case Reduce::kScalar:
      return v[0];
    case Reduce::kComponent:
      return v[component];
    case Reduce::kSum:
    case Reduce::kMean: {
      double sum = 0.0;
      for (const double x : v) sum += x;
      return reduce == Reduce::kSum ? sum : sum / static_cast<double>(v.size());
    }
    case Reduce::kMax: {
      double best = v[0];
      for (const double x : v) best = std::isnan(x) ? x : std::max(best, x);
      return best;
    }
  }
  return v[0];
}

std::string Aggregate::text() const {
  switch (kind) {
    case Kind::kMean:
      return "mean";
    case Kind::kMax:
      return "max";
    case Kind::kPercentile:
      return "p" + format_double(percentile);
  }
  return "mean";
}

double Aggregate::of(std::vector<double> values) const {
  if (values.empty()) return std::nan("");
  switch (kind) {
    case Kind::kMean: {
      double sum = 0.0;
      for (const double x : values) sum += x;  // in sample order: the same sum every time
      return sum / static_cast<double>(values.size());
    }
    case Kind::kMax:
      return *std::max_element(values.begin(), values.end());
    case Kind::kPercentile:
      std::sort(values.begin(), values.end());
      return rovsmc::percentile(values, percentile);
  }
  return std::nan("");
}

double Constraint::violation(double a) const {
  if (std::isnan(a)) return 1.0;
  return max == 0.0 ? a - max : (a - max) / std::abs(max);
}

std::size_t Tuning::dimension() const {
  std::size_t n = 0;
  for (const TunedKey& k : keys) n += static_cast<std::size_t>(k.size());
  return n;
}

std::vector<std::string> Tuning::value_columns() const {
  std::vector<std::string> c;
  for (const TunedKey& k : keys) {
    if (k.per_dof) {
      for (std::string_view d : kPositionAxes) c.push_back(k.key + "_" + std::string(d));
    } else {
      c.push_back(k.key);
    }
  }
  return c;
}

std::vector<double> Tuning::start() const {
  std::vector<double> x;
  for (const TunedKey& k : keys) x.insert(x.end(), k.start.begin(), k.start.end());
  return x;
}

std::vector<std::vector<double>> Tuning::numbers(const std::vector<double>& values) const {
  std::vector<std::vector<double>> out;
  std::size_t j = 0;
  for (const TunedKey& k : keys) {
    const auto n = static_cast<std::size_t>(k.size());
    out.emplace_back(values.begin() + static_cast<std::ptrdiff_t>(j),
                     values.begin() + static_cast<std::ptrdiff_t>(j + n));
    j += n;
  }
  return out;
}

Study Tuning::study_with(const std::vector<double>& values) const {
  return with_set(study, overrides(values), numbers(values));
}

std::vector<std::string> Tuning::overrides(const std::vector<double>& values) const {
  std::vector<std::string> o;
  std::size_t j = 0;
  for (const TunedKey& k : keys) {
    if (k.per_dof) {
      o.push_back(k.key + "=[" + format_double(values[j]) + "," + format_double(values[j + 1]) +
                  "," + format_double(values[j + 2]) + "," + format_double(values[j + 3]) + "]");
    } else {
      o.push_back(k.key + "=" + format_double(values[j]));
    }
    j += static_cast<std::size_t>(k.size());
  }
  return o;
}

std::vector<std::int64_t> Tuning::tuning_samples() const {
  std::vector<std::int64_t> s;
  for (std::int64_t i = 0; i < study.samples; ++i) s.push_back(i);
  return s;
}

std::vector<std::int64_t> Tuning::held_out_samples() const {
  std::vector<std::int64_t> s;
  for (std::int64_t i = 0; i < held_out; ++i) s.push_back(study.samples + i);
  return s;
}

}  // namespace rovsmc
