// The tuner's optimizer driver: NLopt's loop in normalized coordinates [0, 1]^n, each point
// evaluated once (tune_evaluation.cpp), the best so far, the budget, the held-out check and the
// nominal runs of the start and the best. The outputs are written by tune_outputs.cpp.
#include "tune.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tune_evaluation.hpp"

namespace rovsmc {

namespace {

using detail::Clock;
using detail::score_of;
using detail::seconds_since;

// A value of key `k` at normalized coordinate u in [0, 1], rounded to 8 significant digits (the
// value run is the value written: history.csv and tuned.yaml show readable numbers).
double to_value(const TunedKey& k, double u) {
  u = std::clamp(u, 0.0, 1.0);
  double v = k.scale == TunedKey::Scale::kLog
                 ? std::exp(std::log(k.min) + u * (std::log(k.max) - std::log(k.min)))
                 : k.min + u * (k.max - k.min);
  char text[32];
  std::snprintf(text, sizeof text, "%.8g", v);
  v = std::strtod(text, nullptr);
  return std::clamp(v, k.min, k.max);
}

double to_unit(const TunedKey& k, double v) {
  const double u = k.scale == TunedKey::Scale::kLog
                       ? (std::log(v) - std::log(k.min)) / (std::log(k.max) - std::log(k.min))
                       : (v - k.min) / (k.max - k.min);
  return std::clamp(u, 0.0, 1.0);
}

double total_violation(const Evaluation& e) {
  double sum = 0.0;
  for (const double v : e.violations) sum += std::max(0.0, v);
  return sum;
}

// a better than b: feasible first, then the lower objective; of two infeasible ones, fewer
// failed samples, then the smaller sum of violations, then the lower score.
bool better(const Evaluation& a, const Evaluation& b) {
  if (a.feasible != b.feasible) return a.feasible;
  if (a.feasible) return a.objective < b.objective;
  if (a.failed != b.failed) return a.failed < b.failed;
  const double va = total_violation(a), vb = total_violation(b);
  if (va != vb) return va < vb;
  return a.score < b.score;
}

const char* result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval";
    case nlopt::FTOL_REACHED:
      return "f_tolerance";
    case nlopt::XTOL_REACHED:
      return "x_tolerance";
    case nlopt::MAXEVAL_REACHED:
      return "max_evaluations";
    case nlopt::MAXTIME_REACHED:
      return "max_time";
    default:
      return "nlopt_failure";
  }
}

// The optimizer's view of the tuning: points in [0, 1]^n, each evaluated once (a cache, so a
// point NLopt asks for again, such as the start, is neither run again nor counted).
class Tuner {
 public:
  Tuner(const Tuning& t, const TuneOptions& o, TuneResult& r)
      : t_(t), o_(o), r_(r), samples_(t.tuning_samples()), start_(t.start()) {
    for (std::size_t j = 0, i = 0; i < t.keys.size(); ++i) {
      for (int d = 0; d < t.keys[i].size(); ++d, ++j) {
        key_of_.push_back(&t.keys[i]);
        u0_.push_back(to_unit(t.keys[i], start_[j]));
      }
    }
  }

  const std::vector<double>& u0() const { return u0_; }
  nlopt::opt* opt = nullptr;

  std::vector<double> values(const double* u) const {
    bool at_start = true;
    for (std::size_t j = 0; j < u0_.size(); ++j) at_start = at_start && u[j] == u0_[j];
    if (at_start) return start_;
    std::vector<double> v;
    for (std::size_t j = 0; j < u0_.size(); ++j) v.push_back(to_value(*key_of_[j], u[j]));
    return v;
  }

  // The evaluation at `values`: from the cache, or run if the budget allows; nullopt when the
  // tuning is to stop (budget, time, interrupt).
  std::optional<std::size_t> at(const std::vector<double>& values) {
    if (const auto hit = cache_.find(values); hit != cache_.end()) return hit->second;
    if (!r_.stop_reason.empty()) return stop();
    if (static_cast<std::int64_t>(r_.history.size()) >= r_.max_evaluations) {
      r_.stop_reason = "max_evaluations";
      return stop();
    }
    if (t_.max_time > 0.0 && seconds_since(start_time_) >= t_.max_time) {
      r_.stop_reason = "max_time";
      return stop();
    }
    Evaluation e = evaluate(t_, values, samples_, o_.threads, r_.normalization, o_.stop);
    if (e.interrupted) {
      r_.interrupted = true;
      r_.stop_reason = "interrupted";
      return stop();
    }
    e.index = static_cast<std::int64_t>(r_.history.size()) + 1;
    if (r_.history.empty()) {
      // The start fixes the normalization of the objective.
      if (std::isfinite(e.objective) && e.objective != 0.0)
        r_.normalization = std::abs(e.objective);
      e.score = score_of(t_, e, r_.normalization);
    }
    r_.history.push_back(std::move(e));
    const std::size_t index = r_.history.size() - 1;
    if (better(r_.history[index], r_.history[r_.best])) r_.best = index;
    r_.history[index].best_so_far = r_.history[r_.best].index;
    cache_.emplace(values, index);
    if (o_.on_evaluation) o_.on_evaluation(r_.history[index], r_.history[r_.best]);
    return index;
  }

  double score(std::size_t i) const { return r_.history[i].score; }
  double violation(std::size_t i, std::size_t c) const { return r_.history[i].violations[c]; }

  // The score NLopt sees at a point it cannot have: the worst so far, so it never looks good.
  double refused() const {
    double worst = 0.0;
    for (const Evaluation& e : r_.history) worst = std::max(worst, e.score);
    return worst;
  }

 private:
  std::optional<std::size_t> stop() {
    if (opt != nullptr) opt->force_stop();
    return std::nullopt;
  }

  const Tuning& t_;
  const TuneOptions& o_;
  TuneResult& r_;
  std::vector<std::int64_t> samples_;
  std::vector<double> start_;
  std::vector<double> u0_;
  std::vector<const TunedKey*> key_of_;
  std::map<std::vector<double>, std::size_t> cache_;
  Clock::time_point start_time_ = Clock::now();
};

double objective_callback(unsigned, const double* u, double*, void* data) {
  Tuner& tuner = *static_cast<Tuner*>(data);
  const std::optional<std::size_t> i = tuner.at(tuner.values(u));
  return i ? tuner.score(*i) : tuner.refused();
}

struct ConstraintData {
  Tuner* tuner;
  std::size_t index;
};

double constraint_callback(unsigned, const double* u, double*, void* data) {
  const ConstraintData& c = *static_cast<ConstraintData*>(data);
  const std::optional<std::size_t> i = c.tuner->at(c.tuner->values(u));
  return i ? c.tuner->violation(*i, c.index) : 0.0;
}

}  // namespace

TuneResult tune(const Tuning& tuning, const TuneOptions& options) {
  TuneResult r;
  r.max_evaluations = options.max_evaluations.value_or(tuning.max_evaluations);
  Tuner tuner(tuning, options, r);
  // Evaluation 1: the start, whatever the algorithm does first.
  const std::vector<double> start = tuning.start();
  if (!tuner.at(start)) {
    r.stop_reason = "interrupted";
    return r;
  }
  const auto n = static_cast<unsigned>(tuning.dimension());
  nlopt::opt opt(static_cast<nlopt::algorithm>(tuning.algorithm->nlopt), n);
  tuner.opt = &opt;
  opt.set_lower_bounds(0.0);
  opt.set_upper_bounds(1.0);
  opt.set_min_objective(objective_callback, &tuner);
  std::vector<ConstraintData> constraints;
  if (tuning.handling == Tuning::Handling::kOptimizer) {
    for (std::size_t c = 0; c < tuning.constraints.size(); ++c) constraints.push_back({&tuner, c});
    for (ConstraintData& c : constraints)
      opt.add_inequality_constraint(constraint_callback, &c, 0.0);
  }
  if (tuning.x_tolerance > 0.0) opt.set_xtol_abs(tuning.x_tolerance);
  // NLopt counts the points it asks for, repeats included; the budget is the tuner's own count
  // of distinct evaluations. This is only a backstop against an algorithm that keeps asking
  // for the points it has.
  opt.set_maxeval(static_cast<int>(std::min<std::int64_t>(10 * r.max_evaluations + 100, 1 << 30)));
  if (!tuning.algorithm->global) opt.set_initial_step(tuning.initial_step);
  if (tuning.population > 0) opt.set_population(static_cast<unsigned>(tuning.population));
  nlopt::srand(tuning.optimizer_seed);
  std::vector<double> u = tuner.u0();
  double f = 0.0;
  try {
    const nlopt::result result = opt.optimize(u, f);
    if (r.stop_reason.empty()) r.stop_reason = result_name(result);
  } catch (const nlopt::forced_stop&) {
    if (r.stop_reason.empty()) r.stop_reason = "forced_stop";
  } catch (const nlopt::roundoff_limited&) {
    if (r.stop_reason.empty()) r.stop_reason = "roundoff_limited";
  } catch (const std::exception& e) {
    if (r.stop_reason.empty()) r.stop_reason = std::string("nlopt: ") + e.what();
  }
  if (r.interrupted) return r;
  const Evaluation& best = r.history[r.best];
  if (tuning.held_out > 0) {
    const std::vector<std::int64_t> held = tuning.held_out_samples();
    for (auto [values, slot] :
         {std::pair{start, &r.held_out_start}, std::pair{best.values, &r.held_out_best}}) {
      Evaluation e = evaluate(tuning, values, held, options.threads, r.normalization, options.stop);
      if (e.interrupted) {
        r.interrupted = true;
        r.stop_reason = "interrupted";
        r.held_out_start.reset();
        r.held_out_best.reset();
        return r;
      }
      *slot = std::move(e);
    }
  }
  r.nominal_start = run_nominal(tuning, start);
  r.nominal_best = run_nominal(tuning, best.values);
  return r;
}

}  // namespace rovsmc
