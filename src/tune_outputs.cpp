// The tuner's outputs: history.csv, summary.json, summary.md and tuned.yaml, each written
// atomically, and no mix of a finished tuning's files and a partial one's.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "json_text.hpp"
#include "rovsmc/csv_log.hpp"
#include "rovsmc/output_file.hpp"
#include "rovsmc/scenario.hpp"
#include "tune.hpp"

namespace rovsmc {

namespace {

namespace fs = std::filesystem;
using detail::Json;

// Whether a sample that ran reports `metric` (metrics.json leaves out the allocation metrics of
// a pseudoinverse run; the summaries do too). With none that ran: the always-reported ones.
bool reported_in_any(const MetricInfo& metric, const std::vector<SampleOutcome>& s) {
  bool any_ok = false;
  for (const SampleOutcome& o : s) {
    if (!o.ok) continue;
    any_ok = true;
    if (metric.reported(o.metrics)) return true;
  }
  return !any_ok && metric.reported_in == nullptr;
}

std::string number_or_empty(double v) {
  return std::isfinite(v) ? format_double(v) : std::string();
}

std::string term_name(const ObjectiveTerm& o) {
  return o.aggregate.text() + "(" + o.metric.text + ")";
}
std::string constraint_name(const Constraint& c) {
  return c.aggregate.text() + "(" + c.metric.text + ")";
}

Json number_json(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

Json numbers_json(const std::vector<double>& v) {
  Json a = Json::array();
  for (const double x : v) a.push_back(number_json(x));
  return a;
}

double rate(const Evaluation& e) {
  return e.samples.empty()
             ? 0.0
             : static_cast<double>(e.successes) / static_cast<double>(e.samples.size());
}

Json evaluation_json(const Tuning& t, const Evaluation& e) {
  Json j;
  j["evaluation"] = e.index;
  j["values"] = numbers_json(e.values);
  j["objective"] = number_json(e.objective);
  j["score"] = number_json(e.score);
  j["feasible"] = e.feasible;
  j["samples"] = e.samples.size();
  j["failed"] = e.failed;
  j["successes"] = e.successes;
  j["success_rate"] = rate(e);
  Json terms = Json::array();
  for (std::size_t i = 0; i < t.objective.size(); ++i) {
    terms.push_back({{"name", term_name(t.objective[i])}, {"value", number_json(e.terms[i])}});
  }
  j["terms"] = terms;
  Json cons = Json::array();
  for (std::size_t i = 0; i < t.constraints.size(); ++i) {
    cons.push_back({{"name", constraint_name(t.constraints[i])},
                    {"value", number_json(e.constraints[i])},
                    {"max", t.constraints[i].max},
                    {"violation", number_json(e.violations[i])}});
  }
  j["constraints"] = cons;
  // Per sample, for the figures: the values of every term's and constraint's metric.
  Json per = Json::array();
  for (const SampleOutcome& s : e.samples) {
    Json row = {{"sample", s.sample},
                {"ok", s.ok},
                {"success", s.success},
                {"terms", numbers_json(s.terms)},
                {"constraints", numbers_json(s.constraints)}};
    if (!s.ok) row["reason"] = s.reason;
    per.push_back(row);
  }
  j["per_sample"] = per;
  // Every metric of metrics.json, the median over the samples that ran.
  Json medians;
  for (const MetricInfo& metric : metric_list()) {
    if (!reported_in_any(metric, e.samples)) continue;  // as metrics.json: the allocation ones
    const std::vector<double> m = median_values(metric, e.samples);
    if (metric.shape == MetricShape::kScalar) {
      medians[std::string(metric.name)] = number_json(m[0]);
      continue;
    }
    Json object = Json::object();
    const std::vector<std::string> names = metric.components(m.size());
    for (std::size_t i = 0; i < m.size(); ++i) object[names[i]] = number_json(m[i]);
    medians[std::string(metric.name)] = object;
  }
  j["medians"] = e.failed == static_cast<std::int64_t>(e.samples.size()) ? Json(nullptr) : medians;
  return j;
}

Json nominal_json(const NominalRun& n) {
  Json j;
  j["status"] = n.ok ? "ok" : "failed";
  if (!n.ok) {
    j["reason"] = n.reason;
    return j;
  }
  for (const MetricInfo& metric : metric_list()) {
    if (!metric.reported(n.metrics)) continue;
    j[std::string(metric.name)] = detail::metric_json(metric, n.metrics);
  }
  return j;
}

std::string md_number(double v) {
  if (!std::isfinite(v)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

std::string percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f %%", 100.0 * fraction);
  return text;
}

std::string file_name(const TuneResult& r, const char* stem, const char* extension) {
  return std::string(stem) + (r.interrupted ? ".partial" : "") + extension;
}

}  // namespace

std::string history_csv(const Tuning& t, const TuneResult& r) {
  std::string s = "evaluation";
  for (const std::string& c : t.value_columns()) s += "," + c;
  s += ",objective,score,feasible,failed,successes,best";
  for (const ObjectiveTerm& o : t.objective) s += "," + term_name(o);
  for (const Constraint& c : t.constraints) s += "," + constraint_name(c);
  s += ",seconds\n";
  for (const Evaluation& e : r.history) {
    s += std::to_string(e.index);
    for (const double v : e.values) s += "," + format_double(v);
    s += "," + number_or_empty(e.objective) + "," + number_or_empty(e.score) + "," +
         (e.feasible ? "1" : "0") + "," + std::to_string(e.failed) + "," +
         std::to_string(e.successes) + "," + std::to_string(e.best_so_far);
    for (const double v : e.terms) s += "," + number_or_empty(v);
    for (const double v : e.constraints) s += "," + number_or_empty(v);
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.3f", e.seconds);
    s += std::string(",") + seconds + "\n";
  }
  return s;
}

std::string tune_summary_json(const Tuning& t, const TuneResult& r) {
  Json j;
  j["generator"] = "rovsmc tune";
  j["tuning"] = t.source;
  j["partial"] = r.interrupted;
  j["controller"] = t.controller;
  j["algorithm"] = t.algorithm->name;
  j["constraint_handling"] = t.handling == Tuning::Handling::kPenalty ? "penalty" : "optimizer";
  j["evaluations"] = r.history.size();
  j["max_evaluations"] = r.max_evaluations;
  j["stop_reason"] = r.stop_reason;
  j["normalization"] = r.normalization;
  j["samples"] = {{"count", t.study.samples}, {"held_out", t.held_out}, {"seed", t.study.seed}};
  Json objective = Json::array();
  for (const ObjectiveTerm& o : t.objective) {
    objective.push_back({{"name", term_name(o)},
                         {"metric", o.metric.text},
                         {"aggregate", o.aggregate.text()},
                         {"weight", o.weight}});
  }
  j["objective"] = objective;
  Json constraints = Json::array();
  for (const Constraint& c : t.constraints) {
    constraints.push_back({{"name", constraint_name(c)},
                           {"metric", c.metric.text},
                           {"aggregate", c.aggregate.text()},
                           {"max", c.max}});
  }
  j["constraints"] = constraints;
  if (r.history.empty()) {
    j["parameters"] = Json::array();
    return detail::json_text(j);
  }
  const Evaluation& start = r.history.front();
  const Evaluation& best = r.history[r.best];
  Json parameters = Json::array();
  const std::vector<std::string> columns = t.value_columns();
  std::size_t j_column = 0;
  for (const TunedKey& k : t.keys) {
    for (int d = 0; d < k.size(); ++d, ++j_column) {
      parameters.push_back({{"column", columns[j_column]},
                            {"key", k.key},
                            {"min", k.min},
                            {"max", k.max},
                            {"scale", k.scale == TunedKey::Scale::kLog ? "log" : "linear"},
                            {"start", start.values[j_column]},
                            {"best", best.values[j_column]}});
    }
  }
  j["parameters"] = parameters;
  j["best_evaluation"] = best.index;
  j["best_feasible"] = best.feasible;
  j["tuning_samples"] = {{"start", evaluation_json(t, start)}, {"best", evaluation_json(t, best)}};
  if (r.held_out_start && r.held_out_best) {
    j["held_out_samples"] = {{"start", evaluation_json(t, *r.held_out_start)},
                             {"best", evaluation_json(t, *r.held_out_best)}};
  } else {
    j["held_out_samples"] = nullptr;
  }
  if (!r.interrupted) {
    j["nominal"] = {{"start", nominal_json(r.nominal_start)},
                    {"best", nominal_json(r.nominal_best)}};
  }
  j["metric_schema"] = detail::metric_schema_json(r.nominal_best.metrics);
  return detail::json_text(j);
}

std::string tune_summary_md(const Tuning& t, const TuneResult& r) {
  std::string s = "# Tuning: " + t.source + "\n\n";
  if (r.interrupted) {
    s += "**PARTIAL: interrupted after " + std::to_string(r.history.size()) +
         " evaluations; the best so far, no held-out check.**\n\n";
  }
  s += "Controller `" + t.controller + "`, algorithm `" + std::string(t.algorithm->name) +
       "`, constraints as " +
       (t.handling == Tuning::Handling::kPenalty ? "penalties" : "the optimizer's") + "; " +
       std::to_string(r.history.size()) + " evaluations of " + std::to_string(r.max_evaluations) +
       " (stopped: " + r.stop_reason + "), " + std::to_string(t.study.samples) +
       " tuning samples, " + std::to_string(t.held_out) + " held-out (seed " +
       std::to_string(t.study.seed) + ").\n\n";
  if (r.history.empty()) return s;
  const Evaluation& start = r.history.front();
  const Evaluation& best = r.history[r.best];
  s += "Best: evaluation " + std::to_string(best.index) +
       (best.feasible ? ", feasible" : ", NOT feasible (the least violation)") + ".\n\n";
  s += "| parameter | min | max | scale | start | best |\n|---|---|---|---|---|---|\n";
  const std::vector<std::string> columns = t.value_columns();
  std::size_t c = 0;
  for (const TunedKey& k : t.keys) {
    for (int d = 0; d < k.size(); ++d, ++c) {
      s += "| `" + columns[c] + "` | " + format_double(k.min) + " | " + format_double(k.max) +
           " | " + (k.scale == TunedKey::Scale::kLog ? "log" : "linear") + " | " +
           format_double(start.values[c]) + " | " + format_double(best.values[c]) + " |\n";
    }
  }
  const bool held = r.held_out_start && r.held_out_best;
  s += "\n| | bound | start, tuning | best, tuning |";
  s += held ? " start, held-out | best, held-out |\n|---|---|---|---|---|---|\n"
            : "\n|---|---|---|---|\n";
  const auto row = [&](const std::string& name, const std::string& bound, auto get) {
    s += "| " + name + " | " + bound + " | " + get(start) + " | " + get(best) + " |";
    if (held) s += " " + get(*r.held_out_start) + " | " + get(*r.held_out_best) + " |";
    s += "\n";
  };
  row("objective", "", [](const Evaluation& e) { return md_number(e.objective); });
  for (std::size_t i = 0; i < t.objective.size(); ++i) {
    row("`" + term_name(t.objective[i]) + "` x " + md_number(t.objective[i].weight), "",
        [i](const Evaluation& e) { return md_number(e.terms[i]); });
  }
  for (std::size_t i = 0; i < t.constraints.size(); ++i) {
    row("`" + constraint_name(t.constraints[i]) + "`", "<= " + md_number(t.constraints[i].max),
        [i](const Evaluation& e) { return md_number(e.constraints[i]); });
  }
  row("samples failed (diverged)", "0", [](const Evaluation& e) {
    return std::to_string(e.failed) + " of " + std::to_string(e.samples.size());
  });
  row("success rate (ok, every constraint per sample)", "",
      [](const Evaluation& e) { return percent(rate(e)); });
  s += "\nEvery metric, the median over the samples that ran (of the max over the DOF or "
       "thrusters):\n";
  s += held ? "\n| metric | unit | start, tuning | best, tuning | start, held-out | best, held-out "
              "|\n|---|---|---|---|---|---|\n"
            : "\n| metric | unit | start, tuning | best, tuning |\n|---|---|---|---|\n";
  for (const MetricInfo& metric : metric_list()) {
    if (!reported_in_any(metric, start.samples)) continue;
    const auto median_of_max = [&metric](const Evaluation& e) {
      std::vector<double> v;
      for (const SampleOutcome& o : e.samples) {
        if (!o.ok) continue;
        double m = -std::numeric_limits<double>::infinity();
        for (const double x : metric.values(o.metrics)) m = std::max(m, x);  // NaN: left out
        if (std::isfinite(m)) v.push_back(m);
      }
      std::sort(v.begin(), v.end());
      return md_number(percentile(v, 50.0));
    };
    s += "| `" + std::string(metric.name) + "` | " + std::string(metric.unit) + " | " +
         median_of_max(start) + " | " + median_of_max(best) + " |";
    if (held)
      s += " " + median_of_max(*r.held_out_start) + " | " + median_of_max(*r.held_out_best) + " |";
    s += "\n";
  }
  s += "\nThe score the optimizer minimized: objective / " + md_number(r.normalization) +
       " (the start's objective)" +
       (t.handling == Tuning::Handling::kPenalty
            ? " + " + md_number(t.penalty) + " x the sum of positive normalized violations"
            : std::string()) +
       " + " + md_number(t.failure_penalty) + " x the failed fraction.\n";
  if (!r.interrupted) {
    s += "\n`tuned.yaml` is the base scenario with the best values; `rovsmc run --scenario "
         "tuned.yaml` reproduces summary.json's `nominal.best` metrics (the base scenario, no "
         "draws).\n";
  }
  return s;
}

std::string tuned_yaml(const Tuning& t, const TuneResult& r) {
  const Evaluation& best = r.history[r.best];
  std::string s;
  if (r.interrupted) {
    s += "# PARTIAL: `rovsmc tune` was interrupted after " + std::to_string(r.history.size()) +
         " evaluations; these are the best values so far, not a finished tuning.\n";
  }
  s += "# Tuned by `rovsmc tune " + t.source + "` (" + std::string(t.algorithm->name) +
       "): evaluation " + std::to_string(best.index) + " of " + std::to_string(r.history.size()) +
       (best.feasible ? ", feasible" : ", NOT feasible") + ", controller " + t.controller +
       ".\n# The base scenario with every key explicit and these values:\n";
  for (const std::string& o : t.overrides(best.values)) s += "#   " + o + "\n";
  return s + to_yaml(tuned_scenario(t, best.values));
}

void write_tune_outputs(const Tuning& t, const TuneResult& r, const std::string& directory) {
  const fs::path dir(directory);
  if (!r.history.empty()) {
    write_file_atomically((dir / file_name(r, "tuned", ".yaml")).string(), tuned_yaml(t, r));
  }
  write_file_atomically((dir / file_name(r, "history", ".csv")).string(), history_csv(t, r));
  write_file_atomically((dir / file_name(r, "summary", ".json")).string(), tune_summary_json(t, r));
  write_file_atomically((dir / file_name(r, "summary", ".md")).string(), tune_summary_md(t, r));
  // Never a mix of a finished tuning and a partial one.
  TuneResult other;
  other.interrupted = !r.interrupted;
  for (const auto& [stem, extension] :
       {std::pair{"tuned", ".yaml"}, std::pair{"history", ".csv"}, std::pair{"summary", ".json"},
        std::pair{"summary", ".md"}}) {
    std::error_code ec;
    fs::remove(dir / file_name(other, stem, extension), ec);
  }
}

}  // namespace rovsmc
