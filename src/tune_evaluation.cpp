// The tuner's evaluation of one point: every sample run (run_samples: deterministic for any
// thread count), each sample's outcome, the aggregates, objective, violations, feasibility and
// score; and the nominal run (the base scenario, no draws) of a point.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include "rovsmc/closed_loop.hpp"
#include "rovsmc/csv_log.hpp"
#include "rovsmc/simulation.hpp"
#include "tune.hpp"
#include "tune_evaluation.hpp"

namespace rovsmc {

// The score of an evaluation (its aggregates computed), for a normalization of the objective.
double detail::score_of(const Tuning& t, const Evaluation& e, double normalization) {
  const auto n = static_cast<double>(e.samples.size());
  const bool none_ok = e.failed == static_cast<std::int64_t>(e.samples.size());
  double score = none_ok ? t.failure_penalty : e.objective / normalization;
  if (t.handling == Tuning::Handling::kPenalty) {
    for (const double v : e.violations) score += t.penalty * std::max(0.0, v);
  }
  if (n > 0) score += t.failure_penalty * static_cast<double>(e.failed) / n;
  return score;
}

namespace {

using detail::Clock;
using detail::score_of;
using detail::seconds_since;

// Aggregates, objective, violations, feasibility and score from the samples' outcomes.
void aggregate(const Tuning& t, Evaluation& e, double normalization) {
  e.failed = 0;
  e.successes = 0;
  for (const SampleOutcome& s : e.samples) {
    if (!s.ok) ++e.failed;
    if (s.success) ++e.successes;
  }
  const auto column = [&](auto member, std::size_t i) {
    std::vector<double> v;
    for (const SampleOutcome& s : e.samples) {
      if (s.ok) v.push_back((s.*member)[i]);
    }
    return v;
  };
  e.terms.clear();
  e.objective = 0.0;
  for (std::size_t i = 0; i < t.objective.size(); ++i) {
    e.terms.push_back(t.objective[i].aggregate.of(column(&SampleOutcome::terms, i)));
    e.objective += t.objective[i].weight * e.terms.back();
  }
  e.constraints.clear();
  e.violations.clear();
  e.feasible = e.failed == 0;
  for (std::size_t i = 0; i < t.constraints.size(); ++i) {
    e.constraints.push_back(t.constraints[i].aggregate.of(column(&SampleOutcome::constraints, i)));
    e.violations.push_back(t.constraints[i].violation(e.constraints.back()));
    if (!(e.violations.back() <= 0.0)) e.feasible = false;
  }
  e.score = score_of(t, e, normalization);
}

SampleOutcome outcome(const Tuning& t, const StudyRun& run) {
  SampleOutcome s;
  s.sample = run.sample;
  const double nan = std::nan("");
  s.terms.assign(t.objective.size(), nan);
  s.constraints.assign(t.constraints.size(), nan);
  if (run.status != StudyRun::Status::kOk) {
    s.reason = std::string(status_name(run.status)) + ": " + run.reason;
    return s;
  }
  s.ok = true;
  s.metrics = run.metrics;
  for (std::size_t i = 0; i < t.objective.size(); ++i) {
    s.terms[i] = t.objective[i].metric.value(run.metrics);
    if (!std::isfinite(s.terms[i])) {
      s.ok = false;
      s.reason = t.objective[i].metric.text + " is not finite";
    }
  }
  for (std::size_t i = 0; i < t.constraints.size(); ++i) {
    s.constraints[i] = t.constraints[i].metric.value(run.metrics);
    if (!std::isfinite(s.constraints[i])) {
      s.ok = false;
      s.reason = t.constraints[i].metric.text + " is not finite";
    }
  }
  if (!s.ok) {
    s.terms.assign(t.objective.size(), nan);
    s.constraints.assign(t.constraints.size(), nan);
    return s;
  }
  s.success = true;
  for (std::size_t i = 0; i < t.constraints.size(); ++i) {
    if (!(s.constraints[i] <= t.constraints[i].max)) s.success = false;
  }
  return s;
}

}  // namespace

std::vector<double> median_values(const MetricInfo& metric, const std::vector<SampleOutcome>& s) {
  std::vector<std::vector<double>> columns;
  for (const SampleOutcome& o : s) {
    if (!o.ok) continue;
    const std::span<const double> v = metric.values(o.metrics);
    columns.resize(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!std::isnan(v[i])) columns[i].push_back(v[i]);
    }
  }
  if (columns.empty()) columns.resize(metric.values(Metrics()).size());  // none ok: NaN
  std::vector<double> out;
  for (std::vector<double>& c : columns) {
    std::sort(c.begin(), c.end());
    out.push_back(percentile(c, 50.0));
  }
  return out;
}

Evaluation evaluate(const Tuning& tuning, const std::vector<double>& values,
                    const std::vector<std::int64_t>& samples, int threads, double normalization,
                    StopRequest stop) {
  const Clock::time_point start = Clock::now();
  Evaluation e;
  e.values = values;
  // The tuned values (already rounded by to_value) set typed on the base read at load.
  const Study study = tuning.study_with(values);
  const std::vector<StudyRun> runs = run_samples(study, samples, threads, stop);
  e.interrupted = runs.size() != samples.size();
  for (const StudyRun& run : runs) {
    if (run.status == StudyRun::Status::kInterrupted) e.interrupted = true;
    e.samples.push_back(outcome(tuning, run));
  }
  aggregate(tuning, e, normalization);
  e.seconds = seconds_since(start);
  return e;
}

Scenario tuned_scenario(const Tuning& tuning, const std::vector<double>& values) {
  return sample_scenario(tuning.study_with(values), Sample{});
}

NominalRun run_nominal(const Tuning& tuning, const std::vector<double>& values) {
  NominalRun n;
  try {
    const Scenario s = tuned_scenario(tuning, values);
    const SimulationResult r = simulate_controller(s, *s.find(tuning.controller),
                                                   tuning.study.external_laws.get(), nullptr);
    n.ok = r.ok;
    n.metrics = r.metrics;
    if (!r.ok) {
      n.reason = "diverged at t = " + format_double(r.fault.time) +
                 " s: " + state_name(r.fault.state_index) + " = " + format_double(r.fault.value);
    }
  } catch (const std::exception& e) {
    n.reason = e.what();
  }
  return n;
}

}  // namespace rovsmc
