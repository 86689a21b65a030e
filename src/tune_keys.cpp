// The tuning file's tables, declared once (tune.hpp): every key with its default, range and
// meaning (tuning_keys: the reader's allowed keys, its messages and docs/tuning.md's table,
// tuning_keys_markdown) and the optimizers (tuning_algorithms: NLopt's, by name).
#include <nlopt.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "rovsmc/output_file.hpp"
#include "tune.hpp"

namespace rovsmc {

namespace {

// Where the number keys go, and the whole numbers' ranges.
bool integer_in(double v, double lo, double hi) {
  return v >= lo && v <= hi && v == std::floor(v);
}
void set_count(Tuning& t, double v) {
  t.study.samples = static_cast<std::int64_t>(v);
}
void set_max_evaluations(Tuning& t, double v) {
  t.max_evaluations = static_cast<std::int64_t>(v);
}

// Every key of a tuning file. The sections' allowed keys are taken from the paths.
constexpr std::array<TuningKeyInfo, 32> kTuningKeys{{
    {"base", "the built-in paper scenario", "a scenario file, relative to the tuning file",
     "the base scenario"},
    {"set", "none", "a list of KEY.PATH=VALUE", "fixed overrides of the base scenario"},
    {"controller", "the base's controller, if it has one only", "a controller of the base",
     "the controller tuned (tuned.yaml keeps the others as they are)"},
    {"tune", "required", "a map of 1 to 20 scenario keys to the maps below",
     "the keys to tune (numeric scenario keys, as for --set)"},
    {"tune.KEY.min", "required", "a finite number; > 0 with scale log", "lower bound"},
    {"tune.KEY.max", "required", "a finite number > min", "upper bound"},
    {"tune.KEY.scale", "linear", "linear or log",
     "the optimizer's coordinate: the value, or its logarithm"},
    {"tune.KEY.per_dof", "false", "true or false",
     "four values (x, y, z, psi) tuned apart; false: one value for all four DOF"},
    {"tune.KEY.start", "the base scenario's value", "in [min, max]; one number, four with per_dof",
     "the start point"},
    {"samples", "one sample, no draws", "a map of the keys below",
     "the vehicles the gains are judged on"},
    {"samples.count", "16 with vary, else 1", "an integer 1..100000",
     "tuning samples: sample indices 0 .. count-1",
     [](double v) { return integer_in(v, 1, 100000); }, set_count},
    {"samples.held_out", "", "an integer 0..1000000",
     "held-out samples: indices count .. count+held_out-1, other draws of the same vary",
     [](double v) { return integer_in(v, 0, 1000000); },
     [](Tuning& t, double v) { t.held_out = static_cast<std::int64_t>(v); },
     [](const Tuning& t) { return static_cast<double>(t.held_out); }},
    {"samples.seed", "", "an integer 0..2^53", "the draws' seed (as a study's)",
     [](double v) { return integer_in(v, 0, 9007199254740992.0); },
     [](Tuning& t, double v) { t.study.seed = static_cast<std::uint64_t>(v); },
     [](const Tuning& t) { return static_cast<double>(t.study.seed); }},
    {"samples.vary", "none", "a study file's vary map (docs/studies.md)",
     "the keys drawn per sample and their distributions"},
    {"objective", "required", "a term (map) or a non-empty list of terms",
     "minimized: the sum of weight x aggregate of the metric"},
    {"objective.metric", "required", "METRIC, METRIC.COMPONENT, METRIC.sum, .max or .mean",
     "a metric of metrics.json (a per-DOF or per-thruster one: a component or a reduction)"},
    {"objective.aggregate", "mean", "mean, max or pP (0 <= P <= 100, e.g. p90)",
     "over the samples that ran (not failed)"},
    {"objective.weight", "1", "a finite number > 0", "the term's weight"},
    {"constraints", "none", "a list of constraints", "aggregate of a metric <= max"},
    {"constraints.metric", "required", "as objective.metric", "the constrained metric"},
    {"constraints.aggregate", "max", "as objective.aggregate", "over the samples that ran"},
    {"constraints.max", "required", "a finite number", "the bound"},
    {"constraint_handling", "penalty", "penalty or optimizer",
     "penalty: added to the score; optimizer: NLopt's inequality constraints (cobyla, isres)"},
    {"penalty", "", "a finite number > 0",
     "score per unit of normalized violation, (aggregate - max) / |max|",
     [](double v) { return v > 0.0; }, [](Tuning& t, double v) { t.penalty = v; },
     [](const Tuning& t) { return t.penalty; }},
    {"failure_penalty", "", "a finite number > 0",
     "score per failed (diverged) fraction of the samples; twice it when none ran",
     [](double v) { return v > 0.0; }, [](Tuning& t, double v) { t.failure_penalty = v; },
     [](const Tuning& t) { return t.failure_penalty; }},
    {"optimizer.algorithm", "bobyqa", "bobyqa, cobyla, subplex, nelder_mead, direct_l, crs2, isres",
     "the NLopt algorithm (docs/tuning.md, Algorithms)"},
    {"optimizer.max_evaluations", "", "an integer 1..1000000",
     "budget of evaluations (each runs every tuning sample), the start included; "
     "--max-evaluations overrides it",
     [](double v) { return integer_in(v, 1, 1000000); }, set_max_evaluations,
     [](const Tuning& t) { return static_cast<double>(t.max_evaluations); }},
    {"optimizer.max_time", "(none)", "a number >= 0 [s]",
     "budget of wall time; the evaluations done then depend on the machine",
     [](double v) { return v >= 0.0; }, [](Tuning& t, double v) { t.max_time = v; },
     [](const Tuning& t) { return t.max_time; }},
    {"optimizer.seed", "", "an integer 0..2^32-1", "NLopt's random numbers (crs2, isres)",
     [](double v) { return integer_in(v, 0, 4294967295.0); },
     [](Tuning& t, double v) { t.optimizer_seed = static_cast<std::uint64_t>(v); },
     [](const Tuning& t) { return static_cast<double>(t.optimizer_seed); }},
    {"optimizer.x_tolerance", "", "0 <= x_tolerance < 1",
     "stop when a step changes every normalized coordinate by less (local algorithms)",
     [](double v) { return v >= 0.0 && v < 1.0; }, [](Tuning& t, double v) { t.x_tolerance = v; },
     [](const Tuning& t) { return t.x_tolerance; }},
    {"optimizer.initial_step", "", "0 < initial_step <= 1",
     "the local algorithms' first step, in normalized coordinates",
     [](double v) { return v > 0.0 && v <= 1.0; }, [](Tuning& t, double v) { t.initial_step = v; },
     [](const Tuning& t) { return t.initial_step; }},
    {"optimizer.population", "(NLopt's default)", "an integer 0..100000",
     "crs2, isres: the population", [](double v) { return integer_in(v, 0, 100000); },
     [](Tuning& t, double v) { t.population = static_cast<int>(v); },
     [](const Tuning& t) { return static_cast<double>(t.population); }},
}};

std::span<const TuningKeyInfo> all_keys() {
  return kTuningKeys;
}

constexpr TuningAlgorithm kAlgorithms[] = {
    {"bobyqa", nlopt::LN_BOBYQA, false, false, false,
     "local, quadratic models of the score (Powell); bounds only"},
    {"cobyla", nlopt::LN_COBYLA, false, true, false,
     "local, linear models; takes the constraints itself (constraint_handling: optimizer)"},
    {"subplex", nlopt::LN_SBPLX, false, false, false,
     "local, Nelder-Mead on subspaces (Rowan); robust to a noisy or kinked score"},
    {"nelder_mead", nlopt::LN_NELDERMEAD, false, false, false, "local, the simplex method"},
    {"direct_l", nlopt::GN_DIRECT_L, true, false, false,
     "global, deterministic: divides the box (Gablonsky and Kelley's locally biased DIRECT)"},
    {"crs2", nlopt::GN_CRS2_LM, true, false, true,
     "global, controlled random search with local mutation (Kaelo and Ali)"},
    {"isres", nlopt::GN_ISRES, true, true, true,
     "global, evolution strategy with stochastic ranking; takes the constraints itself"},
};

std::string cell(std::string_view s) {
  std::string out;
  for (const char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

std::span<const TuningKeyInfo> tuning_keys() {
  return all_keys();
}

const TuningKeyInfo& max_evaluations_key() {
  static constexpr std::size_t kAt = [] {
    std::size_t i = 0;
    while (kTuningKeys[i].set != set_max_evaluations) ++i;  // out of the table: not a constant
    return i;
  }();
  return kTuningKeys[kAt];
}

std::string tuning_keys_markdown() {
  std::string s =
      "| key | default | allowed | meaning |\n"
      "|---|---|---|---|\n";
  const Tuning defaults;
  for (const TuningKeyInfo& k : all_keys()) {
    std::string fallback(k.fallback);
    if (k.get != nullptr) {
      fallback = format_double(k.get(defaults)) + (fallback.empty() ? "" : " " + fallback);
    }
    s += "| `" + std::string(k.path) + "` | " + cell(fallback) + " | " + cell(k.allowed) + " | " +
         cell(k.description) + " |\n";
  }
  return s;
}

std::span<const TuningAlgorithm> tuning_algorithms() {
  return kAlgorithms;
}

}  // namespace rovsmc
