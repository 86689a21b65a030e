// Scenario files: the paper's scenario as the default, the schema's forms (fractions, per-DOF
// lists, gains, presets), --set overrides, exact round trips through to_yaml, and one clear
// error per class of bad input.
#include "rovsmc/scenario.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "rovsmc/csv_log.hpp"
#include "rovsmc/rovsmc_c.h"
#include "rovsmc/sampled_controller.hpp"
#include "rovsmc/simulation.hpp"
#include "rovsmc/thrusters.hpp"

// The repository root, so that the test finds scenarios/paper.yaml from any build directory.
#ifndef ROVSMC_SOURCE_DIR
#define ROVSMC_SOURCE_DIR ""
#endif

namespace rovsmc {
namespace {

using Overrides = std::vector<std::string>;

// A file of the repository, e.g. "scenarios/paper.yaml"; empty when not found.
std::string source_path(const std::string& file) {
  for (const std::string& dir : {std::string(ROVSMC_SOURCE_DIR), std::string("."),
                                 std::string(".."), std::string("../..")}) {
    if (dir.empty()) continue;
    std::string path = dir + "/" + file;
    if (std::ifstream(path).good()) return path;
  }
  return "";
}

std::string paper_yaml_path() {
  return source_path("scenarios/paper.yaml");
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string write_temp(const std::string& name, const std::string& text) {
  std::string path = testing::TempDir() + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

Vec4 v4(double a, double b, double c, double d) {
  return Vec4(a, b, c, d);
}
Vec4 all(double v) {
  return Vec4::Constant(v);
}

// --- Bit-for-bit comparison of every field a scenario file can set.

bool same(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

void expect_same(double a, double b, const std::string& what) {
  EXPECT_TRUE(same(a, b)) << what << ": " << a << " vs " << b;
}
void expect_same(const Vec4& a, const Vec4& b, const std::string& what) {
  for (int i = 0; i < kDof; ++i) expect_same(a[i], b[i], what + "[" + std::to_string(i) + "]");
}
void expect_same(const Derivatives4& a, const Derivatives4& b, const std::string& what) {
  expect_same(a.vec(), b.vec(), what);
}
void expect_same(const GainLaw& a, const GainLaw& b, const std::string& what) {
  EXPECT_EQ(a.adaptive, b.adaptive) << what;
  expect_same(a.initial, b.initial, what + ".initial");
  expect_same(a.rate, b.rate, what + ".rate");
  expect_same(a.leakage, b.leakage, what + ".leakage");
}
void expect_same(const SineParameters& a, const SineParameters& b, const std::string& what) {
  expect_same(a.amplitude, b.amplitude, what + ".amplitude");
  expect_same(a.frequency_hz, b.frequency_hz, what + ".frequency_hz");
  expect_same(a.phase, b.phase, what + ".phase");
  expect_same(a.offset, b.offset, what + ".offset");
}
void expect_same(const ControllerParameters& a, const ControllerParameters& b,
                 const std::string& what) {
  expect_same(a.observer.gamma1, b.observer.gamma1, what + ".observer.gamma1");
  expect_same(a.observer.gamma2, b.observer.gamma2, what + ".observer.gamma2");
  expect_same(a.observer.filter_time_constant, b.observer.filter_time_constant,
              what + ".observer.filter_time_constant");
  expect_same(a.law.alpha, b.law.alpha, what + ".law.alpha");
  expect_same(a.law.beta, b.law.beta, what + ".law.beta");
  expect_same(a.law.k1, b.law.k1, what + ".law.k1");
  expect_same(a.law.k2, b.law.k2, what + ".law.k2");
  expect_same(a.law.phi, b.law.phi, what + ".law.phi");
  expect_same(a.law.boundary_layer, b.law.boundary_layer, what + ".law.boundary_layer");
  expect_same(a.law.gain, b.law.gain, what + ".law.gain");
}

void expect_same(const VehicleParameters& v, const VehicleParameters& w, const std::string& what) {
  expect_same(v.mass, w.mass, what + ".mass");
  expect_same(v.weight, w.weight, what + ".weight");
  expect_same(v.buoyancy, w.buoyancy, what + ".buoyancy");
  expect_same(v.inertia_z, w.inertia_z, what + ".inertia_z");
  expect_same(v.added_mass, w.added_mass, what + ".added_mass");
  expect_same(v.linear_damping, w.linear_damping, what + ".linear_damping");
  expect_same(v.quadratic_damping, w.quadratic_damping, what + ".quadratic_damping");
}

void expect_identical(const Scenario& a, const Scenario& b) {
  const SimulationSettings& s = a.simulation;
  const SimulationSettings& t = b.simulation;
  expect_same(s.duration, t.duration, "simulation.duration");
  expect_same(s.step, t.step, "simulation.step");
  expect_same(s.log_interval, t.log_interval, "simulation.log_interval");
  expect_same(s.settling_time, t.settling_time, "simulation.settling_time");
  expect_same(s.convergence_band, t.convergence_band, "simulation.convergence_band");
  expect_same(s.observer_convergence_band, t.observer_convergence_band,
              "simulation.observer_convergence_band");
  expect_same(s.divergence_limit, t.divergence_limit, "simulation.divergence_limit");

  expect_same(a.loop.plant, b.loop.plant, "vehicle");

  const ThrusterParameters& p = a.loop.thrusters;
  const ThrusterParameters& q = b.loop.thrusters;
  expect_same(p.angle_deg, q.angle_deg, "thrusters.angle_deg");
  expect_same(p.lever_arm, q.lever_arm, "thrusters.lever_arm");
  expect_same(p.max_forward, q.max_forward, "thrusters.max_forward");
  expect_same(p.max_backward, q.max_backward, "thrusters.max_backward");
  expect_same(p.time_constant, q.time_constant, "thrusters.time_constant");
  EXPECT_EQ(p.saturate, q.saturate) << "thrusters.saturate";
  ASSERT_EQ(p.layout.size(), q.layout.size()) << "thrusters.layout";
  for (std::size_t i = 0; i < p.layout.size(); ++i) {
    const ThrusterSpec& x = p.layout[i];
    const ThrusterSpec& y = q.layout[i];
    const std::string at = "thrusters.layout[" + std::to_string(i) + "]";
    EXPECT_EQ(x.name, y.name) << at;
    for (int k = 0; k < 3; ++k) {
      expect_same(x.position[k], y.position[k], at + ".position");
      expect_same(x.direction[k], y.direction[k], at + ".direction");
    }
    expect_same(x.max_forward, y.max_forward, at + ".max_forward");
    expect_same(x.max_backward, y.max_backward, at + ".max_backward");
    expect_same(x.time_constant, y.time_constant, at + ".time_constant");
  }

  expect_same(a.loop.nominal_scale, b.loop.nominal_scale, "nominal_scale");
  ASSERT_EQ(a.loop.nominal_vehicle.has_value(), b.loop.nominal_vehicle.has_value());
  if (a.loop.nominal_vehicle) {
    expect_same(*a.loop.nominal_vehicle, *b.loop.nominal_vehicle, "nominal_vehicle");
  }
  expect_same(a.loop.reference, b.loop.reference, "reference");
  expect_same(a.loop.disturbance, b.loop.disturbance, "disturbance");

  expect_same(a.initial.eta, b.initial.eta, "initial.eta");
  expect_same(a.initial.nu, b.initial.nu, "initial.nu");
  expect_same(a.initial.eta_hat, b.initial.eta_hat, "initial.eta_hat");
  expect_same(a.initial.nu_hat, b.initial.nu_hat, "initial.nu_hat");

  const SensorParameters& m = a.loop.sensor;
  const SensorParameters& n = b.loop.sensor;
  expect_same(m.noise_std, n.noise_std, "sensor.noise_std");
  expect_same(m.bias, n.bias, "sensor.bias");
  expect_same(m.quantization, n.quantization, "sensor.quantization");
  expect_same(m.rate_hz, n.rate_hz, "sensor.rate_hz");
  expect_same(m.latency, n.latency, "sensor.latency");
  EXPECT_EQ(m.seed, n.seed) << "sensor.seed";

  const CurrentParameters& c = a.loop.current;
  const CurrentParameters& e = b.loop.current;
  expect_same(c.speed, e.speed, "current.speed");
  expect_same(c.direction, e.direction, "current.direction");
  expect_same(c.vertical, e.vertical, "current.vertical");
  const std::array<std::pair<const GaussMarkovAxis*, const GaussMarkovAxis*>, 3> axes = {
      {{&c.gauss_markov.x, &e.gauss_markov.x},
       {&c.gauss_markov.y, &e.gauss_markov.y},
       {&c.gauss_markov.z, &e.gauss_markov.z}}};
  for (const auto& [g, h] : axes) {
    expect_same(g->time_constant, h->time_constant, "current.gauss_markov.time_constant");
    expect_same(g->std, h->std, "current.gauss_markov.std");
    expect_same(g->limit, h->limit, "current.gauss_markov.limit");
    EXPECT_EQ(g->seed, h->seed) << "current.gauss_markov.seed";
  }
  expect_same(c.gauss_markov.sample_period, e.gauss_markov.sample_period,
              "current.gauss_markov.sample_period");

  ASSERT_EQ(a.controllers.size(), b.controllers.size());
  for (std::size_t i = 0; i < a.controllers.size(); ++i) {
    EXPECT_EQ(a.controllers[i].name, b.controllers[i].name);
    expect_same(a.controllers[i].parameters, b.controllers[i].parameters,
                "controllers." + a.controllers[i].name);
    EXPECT_TRUE(same(a.controllers[i].sampling.rate_hz, b.controllers[i].sampling.rate_hz));
    EXPECT_EQ(a.controllers[i].sampling.substeps, b.controllers[i].sampling.substeps);
    EXPECT_EQ(a.controllers[i].sampling.integrator, b.controllers[i].sampling.integrator);
  }
}

// --- Errors.

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ScenarioError thrown";
  return "";
}

std::string parse_error(const std::string& yaml, const Overrides& overrides = {}) {
  return error_of([&] { parse_scenario(yaml, "x.yaml", overrides); });
}

std::string override_error(const Overrides& overrides) {
  return error_of([&] { default_scenario_with(overrides); });
}

testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

// ---------------------------------------------------------------------------------------------
// The paper's scenario.

TEST(PaperScenario, FileIsTheEmbeddedDefaultText) {
  const std::string path = paper_yaml_path();
  ASSERT_FALSE(path.empty()) << "scenarios/paper.yaml not found; define ROVSMC_SOURCE_DIR";
  EXPECT_EQ(read_text(path), std::string(default_scenario_yaml()))
      << "the library was built from another scenarios/paper.yaml (re-run CMake)";
}

// Every leaf of a YAML tree as "a.b.c" (list items "a.b[2]") -> its text.
void leaves(const YAML::Node& node, const std::string& path,
            std::map<std::string, std::string>& out) {
  if (node.IsMap()) {
    for (const auto& e : node) {
      const std::string key = e.first.as<std::string>();
      leaves(e.second, path.empty() ? key : path + "." + key, out);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      leaves(node[i], path + "[" + std::to_string(i) + "]", out);
    }
  } else {
    out[path] = node.Scalar();
  }
}

// Two scalars that a scenario reads as the same value: equal numbers (9/7 as 9.0 / 7.0, 1.0e6
// as 1000000) or equal text.
bool same_value(const std::string& a, const std::string& b) {
  const auto value = [](const std::string& text, double& out) {
    const std::size_t slash = text.find('/');
    char* end = nullptr;
    out = std::strtod(text.c_str(), &end);
    if (slash != std::string::npos && end == text.c_str() + slash) {
      out /= std::strtod(text.c_str() + slash + 1, &end);
    }
    return !text.empty() && end == text.c_str() + text.size();
  };
  double x = 0.0, y = 0.0;
  if (value(a, x) && value(b, y)) return x == y;
  return a == b;
}

// The writer writes every field of the field lists with its default (the struct's in-class
// default; a controller's preset): so scenarios/paper.yaml must hold exactly these keys with
// these values. A key added to a list and not to paper.yaml (or the reverse) fails here.
TEST(PaperScenario, FileHasEveryFieldWithItsDefaultAndNothingElse) {
  const std::string path = paper_yaml_path();
  ASSERT_FALSE(path.empty()) << "scenarios/paper.yaml not found; define ROVSMC_SOURCE_DIR";
  std::map<std::string, std::string> paper, fields;
  leaves(YAML::LoadFile(path), "", paper);
  leaves(YAML::Load(to_yaml(default_scenario())), "", fields);
  for (const auto& [key, value] : fields) {
    const auto it = paper.find(key);
    if (it == paper.end()) {
      ADD_FAILURE() << key << " is a field (default " << value << ") missing from " << path;
    } else {
      EXPECT_TRUE(same_value(it->second, value))
          << key << ": " << path << " has " << it->second << ", the default is " << value;
    }
  }
  for (const auto& [key, value] : paper) {
    EXPECT_TRUE(fields.count(key) == 1) << path << " has " << key << ", which is not a field";
  }
  EXPECT_GT(fields.size(), 80u);  // the walk found the lists
}

// docs/scenario-keys.md is generated from the field lists (`rovsmc scenario --keys`).
TEST(PaperScenario, KeyTableInTheDocsIsCurrent) {
  const std::string path = source_path("docs/scenario-keys.md");
  ASSERT_FALSE(path.empty()) << "docs/scenario-keys.md not found; define ROVSMC_SOURCE_DIR";
  EXPECT_EQ(read_text(path), scenario_keys_markdown())
      << "docs/scenario-keys.md is stale: run `rovsmc scenario --keys > docs/scenario-keys.md`";
  EXPECT_NE(scenario_keys_markdown().find("| `vehicle.weight` | N | 50 | weight > 0 |"),
            std::string::npos);
}

// The fuzzers' dictionary names every key of the field lists (the table's key paths).
TEST(PaperScenario, FuzzDictionaryHasEveryKey) {
  const std::string path = source_path("fuzz/scenario.dict");
  ASSERT_FALSE(path.empty()) << "fuzz/scenario.dict not found; define ROVSMC_SOURCE_DIR";
  const std::string dictionary = read_text(path);
  const std::string table = scenario_keys_markdown();
  std::size_t keys = 0;
  for (std::size_t at = table.find("\n| `"); at != std::string::npos;
       at = table.find("\n| `", at + 1)) {
    const std::size_t start = at + 4;
    const std::string key_path = table.substr(start, table.find('`', start) - start);
    std::stringstream parts(key_path);
    for (std::string part; std::getline(parts, part, '.');) {
      if (part == "NAME" || part == "*") continue;
      ++keys;
      EXPECT_NE(dictionary.find("\"" + part + "\""), std::string::npos)
          << "'" << part << "' (of " << key_path << ") is not in " << path;
    }
  }
  EXPECT_GT(keys, 80u);
}

// One rule set: a value the scenario refuses, the kernel and the C API refuse with the same
// allowed range (the scenario once required weight > 0 where the kernel took weight >= 0).
TEST(PaperScenario, EveryEntryPointUsesTheSameRules) {
  const auto kernel_error = [](const SampledControllerParameters& p) -> std::string {
    try {
      validate(p);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  SampledControllerParameters p;
  p.nominal_vehicle.weight = 0.0;  // W = m g > 0 for a vehicle with mass
  EXPECT_EQ(kernel_error(p),
            "SampledControllerParameters.nominal_vehicle.weight: 0 is out of range; allowed: "
            "weight > 0");
  EXPECT_EQ(error_of([] { parse_scenario("nominal_vehicle: {weight: 0}\n", "x.yaml"); }),
            "x.yaml:1:27: nominal_vehicle.weight: 0 is out of range; allowed: weight > 0");
  p = {};
  p.nominal_vehicle.buoyancy = 0.0;
  EXPECT_NE(kernel_error(p).find("allowed: buoyancy > 0"), std::string::npos);
  p = {};
  p.nominal_vehicle.linear_damping.heave = 1.0;
  EXPECT_NE(kernel_error(p).find("nominal_vehicle.linear_damping.Z_w: 1 is out of range; "
                                 "allowed: Z_w <= 0 (D(nu) is minus"),
            std::string::npos);
  p = {};
  p.controller.law.gain = GainLaw::fixed(Vec4(1.0, -1.0, 1.0, 1.0));  // K >= 0, as in a file
  EXPECT_EQ(kernel_error(p),
            "SampledControllerParameters.controller.law.gain.initial[1]: -1 is out of range; "
            "allowed: initial >= 0");
  p = {};
  p.controller.observer.gamma2.rate[3] = 0.0;
  EXPECT_EQ(kernel_error(p),
            "SampledControllerParameters.controller.observer.gamma2.rate[3]: 0 is out of range; "
            "allowed: rate > 0");

  rovsmc_controller_config config;
  rovsmc_controller_config_init(&config);
  config.nominal_scale = 0.0;
  rovsmc_controller* c = nullptr;
  char message[256];
  EXPECT_EQ(rovsmc_controller_create(&config, &c, message, sizeof message),
            ROVSMC_INVALID_ARGUMENT);
  EXPECT_STREQ(message,
               "rovsmc_controller_config.nominal_scale: 0 is out of range; allowed: "
               "nominal_scale > 0");
  EXPECT_TRUE(contains(error_of([] { parse_scenario("nominal_scale: 0\n", "x.yaml"); }),
                       "nominal_scale: 0 is out of range; allowed: nominal_scale > 0"));
}

TEST(PaperScenario, FileAndEmbeddedTextParseToTheDefault) {
  const std::string path = paper_yaml_path();
  ASSERT_FALSE(path.empty()) << "scenarios/paper.yaml not found; define ROVSMC_SOURCE_DIR";
  expect_identical(load_scenario(path), default_scenario());
  expect_identical(parse_scenario(std::string(default_scenario_yaml()), "embedded"),
                   default_scenario());
  expect_identical(default_scenario_with({}), default_scenario());
}

TEST(PaperScenario, SectionIvSettings) {
  const Scenario s = default_scenario();
  EXPECT_EQ(s.simulation.step, 0.0002);  // RK4 step
  EXPECT_EQ(s.simulation.duration, 50.0);
  EXPECT_EQ(s.simulation.steps(), 250000);
  EXPECT_EQ(s.loop.nominal_scale, 0.8);             // model 20% smaller than the plant
  EXPECT_EQ(s.loop.reference.amplitude, all(0.1));  // eta_d = 0.1 sin(0.1 pi t)
  EXPECT_EQ(s.loop.reference.frequency_hz, all(0.05));
  EXPECT_EQ(s.loop.reference.phase, all(0.0));
  EXPECT_EQ(s.loop.disturbance.amplitude, all(0.1));  // d = 0.1 sin(0.2 pi t)
  EXPECT_EQ(s.loop.disturbance.frequency_hz, all(0.1));
  EXPECT_EQ(s.initial.eta, all(-0.2));
  EXPECT_EQ(s.initial.nu, all(0.0));
  EXPECT_EQ(s.initial.eta_hat, all(0.0));
  EXPECT_EQ(s.initial.nu_hat, all(-0.2));
}

TEST(PaperScenario, TableOneVehicleAndThrusters) {
  const Scenario s = default_scenario();
  const VehicleParameters& v = s.loop.plant;
  EXPECT_EQ(v.mass, 5.1);
  EXPECT_EQ(v.weight, 50.0);
  EXPECT_EQ(v.buoyancy, 50.4);
  EXPECT_EQ(v.inertia_z, 0.9);
  EXPECT_EQ(v.added_mass.vec(), v4(-3.3, -4.3, -6.4, -1.8));
  EXPECT_EQ(v.linear_damping.vec(), v4(-11.2, -13.5, -16.5, -9.6));
  EXPECT_EQ(v.quadratic_damping.vec(), v4(-3.2, -2.7, -3.5, -1.3));
  const ThrusterParameters& t = s.loop.thrusters;
  EXPECT_EQ(t.angle_deg, 30.0);
  EXPECT_EQ(t.lever_arm, 0.1);
  EXPECT_EQ(t.max_forward, 1.6);
  EXPECT_EQ(t.max_backward, -3.2);
  EXPECT_EQ(t.time_constant, 0.2);
  EXPECT_TRUE(t.saturate);
}

TEST(PaperScenario, TableTwoControllers) {
  const Scenario s = default_scenario();
  ASSERT_EQ(s.controllers.size(), 3u);
  EXPECT_EQ(s.controllers[0].name, "antsmc");
  EXPECT_EQ(s.controllers[1].name, "ntsmc");
  EXPECT_EQ(s.controllers[2].name, "smc");

  // ANTSMC: ASMO with adaptive gamma2 (p0 = 9, eps0 = 0.05) and adaptive K (p = 9, eps = 0.05),
  // both from 0; alpha = 9/7, k1 = k2 = 1, phi = 3/7.
  const ControllerParameters& a = s.find("antsmc")->parameters;
  EXPECT_EQ(a.observer.gamma1, all(8.0));
  EXPECT_TRUE(a.observer.gamma2.adaptive);
  EXPECT_EQ(a.observer.gamma2.rate, all(9.0));
  EXPECT_EQ(a.observer.gamma2.leakage, all(0.05));
  EXPECT_EQ(a.observer.gamma2.initial, all(0.0));
  EXPECT_EQ(a.law.alpha, all(9.0 / 7.0));
  EXPECT_EQ(a.law.beta, all(1.0));
  EXPECT_EQ(a.law.k1, all(1.0));
  EXPECT_EQ(a.law.k2, all(1.0));
  EXPECT_EQ(a.law.phi, all(3.0 / 7.0));
  EXPECT_TRUE(a.law.gain.adaptive);
  EXPECT_EQ(a.law.gain.rate, all(9.0));
  EXPECT_EQ(a.law.gain.leakage, all(0.05));
  EXPECT_EQ(a.law.gain.initial, all(0.0));
  EXPECT_EQ(a.law.boundary_layer, all(0.0));

  // NTSMC (eq. 63): SMO with gamma2 = 3, fixed K = 3, k1 = k2 = 0, alpha = 9/7.
  const ControllerParameters& n = s.find("ntsmc")->parameters;
  EXPECT_FALSE(n.observer.gamma2.adaptive);
  EXPECT_EQ(n.observer.gamma2.initial, all(3.0));
  EXPECT_FALSE(n.law.gain.adaptive);
  EXPECT_EQ(n.law.gain.initial, all(3.0));
  EXPECT_EQ(n.law.k1, all(0.0));
  EXPECT_EQ(n.law.k2, all(0.0));
  EXPECT_EQ(n.law.alpha, all(9.0 / 7.0));

  // SMC (eq. 64): NTSMC with alpha = 1.
  const ControllerParameters& m = s.find("smc")->parameters;
  EXPECT_EQ(m.law.alpha, all(1.0));
  EXPECT_EQ(m.law.gain.initial, all(3.0));

  // The presets are the same numbers.
  expect_same(a, antsmc_preset(), "antsmc");
  expect_same(n, ntsmc_preset(), "ntsmc");
  expect_same(m, smc_preset(), "smc");
}

TEST(PaperScenario, FindByName) {
  const Scenario s = default_scenario();
  ASSERT_NE(s.find("ntsmc"), nullptr);
  EXPECT_EQ(s.find("ntsmc")->name, "ntsmc");
  EXPECT_EQ(s.find("nope"), nullptr);
}

// ---------------------------------------------------------------------------------------------
// The schema's forms.

TEST(ParseScenario, EmptyOrCommentOnlyFileIsTheDefault) {
  expect_identical(parse_scenario("", "empty.yaml"), default_scenario());
  expect_identical(parse_scenario("# nothing here\n", "comment.yaml"), default_scenario());
}

TEST(ParseScenario, MissingKeysTakeThePapersValues) {
  const Scenario s = parse_scenario("vehicle:\n  mass: 6\nsimulation: {duration: 20}\n", "x");
  Scenario expected = default_scenario();
  expected.loop.plant.mass = 6.0;
  expected.simulation.duration = 20.0;
  expect_identical(s, expected);
}

TEST(ParseScenario, EmptySectionIsAllDefaults) {
  expect_identical(parse_scenario("vehicle:\nthrusters:\n", "x"), default_scenario());
}

TEST(ParseScenario, FractionsAreExactQuotients) {
  const Scenario s = parse_scenario(
      "controllers:\n"
      "  antsmc:\n"
      "    law: {alpha: 7/5, phi: 1/3}\n"
      "reference: {offset: [-3/7, 1.5/0.5, +2/4, 1e-1/2]}\n",
      "x");
  const ControllerParameters& a = s.find("antsmc")->parameters;
  EXPECT_EQ(a.law.alpha, all(7.0 / 5.0));
  EXPECT_EQ(a.law.phi, all(1.0 / 3.0));
  EXPECT_EQ(s.loop.reference.offset, v4(-3.0 / 7.0, 3.0, 0.5, 0.05));
}

TEST(ParseScenario, ScalarsBroadcastAndListsArePerDof) {
  const Scenario s = parse_scenario(
      "reference: {amplitude: [0.1, 0, 0, 0.2], frequency_hz: 0.02}\n"
      "initial: {eta: [1, 2, 3, 4]}\n"
      "controllers:\n"
      "  antsmc: {observer: {gamma1: [5, 6, 7, 8]}, law: {k1: 2}}\n",
      "x");
  EXPECT_EQ(s.loop.reference.amplitude, v4(0.1, 0, 0, 0.2));
  EXPECT_EQ(s.loop.reference.frequency_hz, all(0.02));
  EXPECT_EQ(s.initial.eta, v4(1, 2, 3, 4));
  EXPECT_EQ(s.find("antsmc")->parameters.observer.gamma1, v4(5, 6, 7, 8));
  EXPECT_EQ(s.find("antsmc")->parameters.law.k1, all(2.0));
}

TEST(ParseScenario, ControllersMapReplacesTheDefaultSetInFileOrder) {
  const Scenario s = parse_scenario(
      "controllers:\n"
      "  smc: {}\n"
      "  layered: {preset: antsmc, law: {boundary_layer: 0.02}}\n",
      "x");
  ASSERT_EQ(s.controllers.size(), 2u);
  EXPECT_EQ(s.controllers[0].name, "smc");
  EXPECT_EQ(s.controllers[1].name, "layered");
  expect_same(s.controllers[0].parameters, smc_preset(), "smc");
  ControllerParameters layered = antsmc_preset();
  layered.law.boundary_layer = all(0.02);
  expect_same(s.controllers[1].parameters, layered, "layered");
  EXPECT_EQ(s.find("antsmc"), nullptr);
}

TEST(ParseScenario, ExplicitPresetOverridesTheName) {
  const Scenario s = parse_scenario("controllers: {smc: {preset: ntsmc}}\n", "x");
  expect_same(s.find("smc")->parameters, ntsmc_preset(), "smc");
}

TEST(ParseScenario, ControllerWithEveryKeyNeedsNoPreset) {
  const Scenario s = parse_scenario(
      "controllers:\n"
      "  custom:\n"
      "    observer: {gamma1: 8, gamma2: 3, filter_time_constant: 0.005}\n"
      "    law: {alpha: 1, beta: 1, k1: 0, k2: 0, phi: 0.5, boundary_layer: 0, gain: 2}\n",
      "x");
  ControllerParameters expected = smc_preset();
  expected.law.phi = all(0.5);
  expected.law.gain = GainLaw::fixed(all(2.0));
  expect_same(s.find("custom")->parameters, expected, "custom");
}

TEST(ParseScenario, GainForms) {
  const Scenario s = parse_scenario(
      "controllers:\n"
      "  a: {preset: ntsmc, law: {gain: [1, 2, 3, 4]}}\n"
      "  b: {preset: ntsmc, law: {gain: {adaptive: true, rate: 2, leakage: 0.1}}}\n"
      "  c: {preset: antsmc, law: {gain: {adaptive: false, value: 5}}}\n"
      "  d: {preset: antsmc, law: {gain: {adaptive: false}}}\n"
      "  e: {preset: antsmc, law: {gain: {rate: 4}}}\n"
      "  f: {preset: ntsmc, observer: {gamma2: {adaptive: false, initial: 2}}}\n",
      "x");
  const auto gain = [&](const char* name) { return s.find(name)->parameters.law.gain; };
  expect_same(gain("a"), GainLaw::fixed(v4(1, 2, 3, 4)), "a");
  // A fixed preset made adaptive starts at 0, as Table II's adaptive gains do.
  expect_same(gain("b"), GainLaw::adapted(all(2.0), all(0.1), all(0.0)), "b");
  expect_same(gain("c"), GainLaw::fixed(all(5.0)), "c");
  // adaptive: false freezes the gain at its initial value.
  expect_same(gain("d"), GainLaw::fixed(all(0.0)), "d");
  // Missing keys of an adaptive gain come from the adaptive preset.
  expect_same(gain("e"), GainLaw::adapted(all(4.0), all(0.05), all(0.0)), "e");
  expect_same(s.find("f")->parameters.observer.gamma2, GainLaw::fixed(all(2.0)), "f");
}

TEST(ParseScenario, LoadScenarioReadsAFile) {
  const std::string path = write_temp("scenario_load.yaml", "nominal_scale: 0.9\n");
  const Scenario s = load_scenario(path, {"thrusters.saturate=false"});
  EXPECT_EQ(s.loop.nominal_scale, 0.9);
  EXPECT_FALSE(s.loop.thrusters.saturate);
}

// ---------------------------------------------------------------------------------------------
// Overrides.

TEST(Override, Scalar) {
  const Scenario s = default_scenario_with({"simulation.duration=5", "simulation.settling_time=1"});
  EXPECT_EQ(s.simulation.duration, 5.0);
  EXPECT_EQ(s.simulation.settling_time, 1.0);
  EXPECT_EQ(s.simulation.step, 0.0002);
}

TEST(Override, FractionAndBool) {
  const Scenario s =
      default_scenario_with({"controllers.ntsmc.law.alpha=7/5", "thrusters.saturate=false"});
  EXPECT_EQ(s.find("ntsmc")->parameters.law.alpha, all(7.0 / 5.0));
  EXPECT_FALSE(s.loop.thrusters.saturate);
  ASSERT_EQ(s.controllers.size(), 3u);
}

TEST(Override, GainFromAdaptiveToFixed) {
  const Scenario s = default_scenario_with({"controllers.antsmc.observer.gamma2=3",
                                            "controllers.antsmc.law.gain={adaptive: false, "
                                            "value: [1, 2, 3, 4]}"});
  const ControllerParameters& a = s.find("antsmc")->parameters;
  expect_same(a.observer.gamma2, GainLaw::fixed(all(3.0)), "gamma2");
  expect_same(a.law.gain, GainLaw::fixed(v4(1, 2, 3, 4)), "gain");
}

TEST(Override, KeyInsideAnAdaptiveGain) {
  const Scenario s = default_scenario_with({"controllers.antsmc.law.gain.rate=4"});
  expect_same(s.find("antsmc")->parameters.law.gain,
              GainLaw::adapted(all(4.0), all(0.05), all(0.0)), "gain");
}

TEST(Override, AddsAControllerFromAPreset) {
  const Scenario s = default_scenario_with({"controllers.foo.preset=smc"});
  ASSERT_EQ(s.controllers.size(), 4u);
  EXPECT_EQ(s.controllers[3].name, "foo");
  expect_same(s.controllers[3].parameters, smc_preset(), "foo");
}

TEST(Override, ListValue) {
  const Scenario s = default_scenario_with({"reference.amplitude=[0.1,0,0,0]"});
  EXPECT_EQ(s.loop.reference.amplitude, v4(0.1, 0, 0, 0));
}

TEST(Override, AppliedInOrder) {
  const Scenario s = default_scenario_with({"nominal_scale=0.5", "nominal_scale=0.7"});
  EXPECT_EQ(s.loop.nominal_scale, 0.7);
}

TEST(Override, ReplacesTheControllersMap) {
  const Scenario s = default_scenario_with({"controllers={smc: {law: {boundary_layer: 0.02}}}"});
  ASSERT_EQ(s.controllers.size(), 1u);
  EXPECT_EQ(s.controllers[0].parameters.law.boundary_layer, all(0.02));
}

TEST(Override, OnAFileWithoutControllersEditsTheDefaultSet) {
  const Scenario s = parse_scenario("vehicle: {mass: 6}\n", "x", {"controllers.antsmc.law.k1=2"});
  ASSERT_EQ(s.controllers.size(), 3u);
  EXPECT_EQ(s.find("antsmc")->parameters.law.k1, all(2.0));
  expect_same(s.find("smc")->parameters, smc_preset(), "smc");
}

TEST(Override, OnAFileWithControllersEditsThoseOnly) {
  const Scenario s =
      parse_scenario("controllers: {smc: {}}\n", "x", {"controllers.mine.preset=antsmc"});
  ASSERT_EQ(s.controllers.size(), 2u);
  EXPECT_EQ(s.controllers[0].name, "smc");
  EXPECT_EQ(s.controllers[1].name, "mine");
}

TEST(Override, CreatesAMissingSection) {
  const Scenario s = parse_scenario("", "x", {"disturbance.phase=[0, 1, 2, 3]"});
  EXPECT_EQ(s.loop.disturbance.phase, v4(0, 1, 2, 3));
  EXPECT_EQ(s.loop.disturbance.amplitude, all(0.1));
}

// ---------------------------------------------------------------------------------------------
// Round trips: to_yaml writes every key, and reads back to the same doubles bit for bit.

TEST(RoundTrip, DefaultScenario) {
  const std::string text = to_yaml(default_scenario());
  EXPECT_EQ(text.rfind("# Resolved rovsmc scenario", 0), 0u) << text;
  EXPECT_EQ(text.find("preset"), std::string::npos);
  expect_identical(parse_scenario(text, "resolved.yaml"), default_scenario());
}

TEST(RoundTrip, NonRoundNumbersAndPerDofLists) {
  Scenario s = default_scenario();
  s.simulation.step = 1.0 / 3.0 * 1e-3;
  s.simulation.duration = 30000 * s.simulation.step;
  s.simulation.log_interval = 3 * s.simulation.step;
  s.simulation.settling_time = 0.1 + 0.2;
  s.simulation.divergence_limit = 1e300;
  s.loop.plant.mass = 5.1 + 0.1 + 0.2;
  s.loop.plant.added_mass.heave = -6.4 / 3.0;
  s.loop.plant.quadratic_damping.yaw = -0.0;
  s.loop.nominal_scale = 0.1 + 0.7;
  s.loop.thrusters.saturate = false;
  s.loop.thrusters.angle_deg = 100.0 / 3.0;
  s.loop.reference.amplitude = v4(0.1 + 0.2, 1.0 / 3.0, -0.0, 1e-7);
  s.loop.disturbance.phase = v4(3.141592653589793, 0, 0, 2.718281828459045);
  s.initial.eta = v4(-0.0, 0.0, -0.0, 0.0);
  s.initial.nu_hat = v4(-0.2, -0.2, -0.2, 1e-310);  // a subnormal
  ControllerParameters c = antsmc_preset();
  c.observer.gamma1 = v4(8, 8.5, 9, 1e5);
  c.observer.gamma2 = GainLaw::adapted(v4(9, 1, 2, 3), all(0.05 + 0.01), v4(0, 0.1, 0, 0));
  c.observer.filter_time_constant = 0.1 + 0.2;
  c.law.alpha = v4(1.0, 1.1, 9.0 / 7.0, 1.9999999999999998);
  c.law.phi = v4(3.0 / 7.0, 0.1, 0.5, 0.9999999999999999);
  c.law.boundary_layer = v4(0.02, 0, 0, 0.0300000001);
  c.law.gain = GainLaw::fixed(v4(3, 0, 1.0 / 3.0, 2));
  s.controllers.push_back({"per-dof_1", c, {}});

  const std::string text = to_yaml(s);
  const Scenario back = parse_scenario(text, "resolved.yaml");
  expect_identical(back, s);
  EXPECT_EQ(to_yaml(back), text);
}

TEST(RoundTrip, NamesThatPlainYamlWouldReadDifferently) {
  Scenario s = default_scenario();
  s.controllers = {
      {"-lead", smc_preset(), {}}, {"null", ntsmc_preset(), {}}, {"123", antsmc_preset(), {}}};
  expect_identical(parse_scenario(to_yaml(s), "resolved.yaml"), s);
}

// Random valid scenarios with a fixed seed: every field survives the text, bit for bit.
TEST(RoundTrip, RandomScenarios) {
  std::mt19937_64 rng(20240611);
  const auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const auto coin = [&] { return std::uniform_int_distribution<int>(0, 1)(rng) == 1; };
  const auto vec = [&](double lo, double hi) {
    return coin() ? all(uniform(lo, hi))
                  : v4(uniform(lo, hi), uniform(lo, hi), uniform(lo, hi), uniform(lo, hi));
  };
  const auto gain = [&] {
    return coin() ? GainLaw::fixed(vec(0, 10))
                  : GainLaw::adapted(vec(0.1, 20), vec(0.001, 1), vec(0, 5));
  };
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    Scenario s = default_scenario();
    SimulationSettings& sim = s.simulation;
    sim.step = uniform(1e-4, 1e-3);
    sim.duration = std::uniform_int_distribution<int>(100, 100000)(rng) * sim.step;
    sim.log_interval = std::uniform_int_distribution<int>(1, 50)(rng) * sim.step;
    if (sim.log_interval > sim.duration) sim.log_interval = sim.step;
    sim.settling_time = uniform(0, sim.duration * 0.99);
    sim.convergence_band = uniform(1e-4, 1);
    sim.observer_convergence_band = uniform(1e-6, 1);
    sim.divergence_limit = uniform(1, 1e12);
    VehicleParameters& v = s.loop.plant;
    v.mass = uniform(1, 10);
    v.weight = uniform(1, 100);
    v.buoyancy = uniform(1, 100);
    v.inertia_z = uniform(0.1, 2);
    v.added_mass = {uniform(-5, 0.5), uniform(-5, 0.5), uniform(-5, 0.5), uniform(-2, 0.05)};
    v.linear_damping = {uniform(-20, 0), uniform(-20, 0), uniform(-20, 0), uniform(-20, 0)};
    v.quadratic_damping = {uniform(-5, 0), uniform(-5, 0), uniform(-5, 0), uniform(-5, 0)};
    ThrusterParameters& t = s.loop.thrusters;
    t.angle_deg = uniform(1, 89);
    t.lever_arm = uniform(0.01, 1);
    t.max_forward = uniform(0.1, 10);
    t.max_backward = uniform(-10, -0.1);
    t.time_constant = uniform(0.01, 1);
    t.saturate = coin();
    s.loop.nominal_scale = uniform(0.5, 1.5);
    if (coin()) {  // the nominal model itself instead of a scale
      s.loop.nominal_scale = 0.8;
      VehicleParameters n = scaled(v, uniform(0.5, 1.5));
      n.mass = uniform(1, 10);
      n.added_mass.yaw = uniform(-2, 0.02);
      n.quadratic_damping.surge = -0.0;
      s.loop.nominal_vehicle = n;
    }
    for (SineParameters* sine : {&s.loop.reference, &s.loop.disturbance}) {
      sine->amplitude = vec(-1, 1);
      sine->frequency_hz = vec(0, 1);
      sine->phase = vec(-3.2, 3.2);
      sine->offset = vec(-1, 1);
    }
    s.initial = {vec(-1, 1), vec(-1, 1), vec(-1, 1), vec(-1, 1)};
    s.controllers.clear();
    const int n = std::uniform_int_distribution<int>(1, 4)(rng);
    for (int i = 0; i < n; ++i) {
      ControllerParameters c;
      c.observer.gamma1 = vec(0.1, 20);
      c.observer.gamma2 = gain();
      c.observer.filter_time_constant = uniform(1e-3, 1e-2);
      for (int d = 0; d < kDof; ++d) c.law.alpha[d] = coin() ? 1.0 : uniform(1.0001, 1.9999);
      c.law.beta = vec(0.1, 5);
      c.law.k1 = vec(0, 5);
      c.law.k2 = vec(0, 5);
      c.law.phi = vec(0.01, 0.99);
      c.law.boundary_layer = vec(0, 0.1);
      c.law.gain = gain();
      s.controllers.push_back({"c" + std::to_string(i), c, {}});
    }
    const std::string text = to_yaml(s);
    Scenario back;
    ASSERT_NO_THROW(back = parse_scenario(text, "random.yaml")) << text;
    expect_identical(back, s);
  }
}

// ---------------------------------------------------------------------------------------------
// The nominal model: nominal_scale x vehicle, or nominal_vehicle itself.

// Table I x 0.8, written out as a scenario block.
constexpr const char* kNominalBlock =
    "nominal_vehicle:\n"
    "  mass: 4.08\n"
    "  weight: 40\n"
    "  buoyancy: 40.32\n"
    "  inertia_z: 0.72\n"
    "  added_mass: {X_udot: -2.64, Y_vdot: -3.44, Z_wdot: -5.12, N_rdot: -1.44}\n"
    "  linear_damping: {X_u: -8.96, Y_v: -10.8, Z_w: -13.2, N_r: -7.68}\n"
    "  quadratic_damping: {X_uu: -2.56, Y_vv: -2.16, Z_ww: -2.8, N_rr: -1.04}\n";

TEST(NominalModel, AScaleThatOverflowsAParameterIsRejected) {
  EXPECT_TRUE(
      contains(parse_error("nominal_scale: 1e308\n"),
               "x.yaml:1:16: nominal_scale: 1.0e+308 makes a parameter of the nominal model "
               "nominal_scale x vehicle infinite"));
  EXPECT_NO_THROW(parse_scenario("nominal_scale: 1e300\n", "x"));
}

TEST(NominalModel, WithoutNominalVehicleIsTheScaleTimesThePlant) {
  const Scenario s = parse_scenario("vehicle: {mass: 7, linear_damping: {Y_v: -20}}\n", "x.yaml");
  EXPECT_FALSE(s.loop.nominal_vehicle.has_value());
  expect_same(nominal_parameters(s.loop), scaled(s.loop.plant, 0.8), "nominal");
  const ClosedLoop loop(s.loop);
  expect_same(loop.nominal_model().parameters(), scaled(s.loop.plant, 0.8), "nominal_model()");
  EXPECT_EQ(loop.nominal_model().parameters().mass, 7 * 0.8);
  EXPECT_EQ(loop.nominal_model().parameters().linear_damping.sway, -20 * 0.8);
  // The paper's scenario, too.
  EXPECT_FALSE(default_scenario().loop.nominal_vehicle.has_value());
  expect_same(ClosedLoop(default_scenario().loop).nominal_model().parameters(),
              scaled(VehicleParameters{}, 0.8), "paper nominal_model()");
}

TEST(NominalModel, NominalVehicleIsTheModelTheClosedLoopUses) {
  const Scenario s = parse_scenario(std::string("vehicle: {mass: 6}\n") + kNominalBlock, "x.yaml",
                                    {"nominal_vehicle.inertia_z=0.5"});
  ASSERT_TRUE(s.loop.nominal_vehicle.has_value());
  const VehicleParameters& n = *s.loop.nominal_vehicle;
  EXPECT_EQ(n.mass, 4.08);
  EXPECT_EQ(n.weight, 40.0);
  EXPECT_EQ(n.buoyancy, 40.32);
  EXPECT_EQ(n.inertia_z, 0.5);  // the override
  EXPECT_EQ(n.added_mass.vec(), v4(-2.64, -3.44, -5.12, -1.44));
  EXPECT_EQ(n.quadratic_damping.vec(), v4(-2.56, -2.16, -2.8, -1.04));
  EXPECT_EQ(s.loop.plant.mass, 6.0);  // the plant is not touched
  EXPECT_EQ(s.loop.plant.inertia_z, 0.9);
  const ClosedLoop loop(s.loop);
  expect_same(loop.nominal_model().parameters(), n, "nominal_model()");
  expect_same(loop.observer().nominal_model().parameters(), n, "observer's model");
  expect_same(loop.plant().parameters(), s.loop.plant, "plant()");
}

TEST(NominalModel, DuplicateKeyInTheBlockIsRejected) {
  EXPECT_TRUE(contains(parse_error(std::string(kNominalBlock) + "  linear_damping: {X_u: -9}\n"),
                       "nominal_vehicle.linear_damping: duplicate key"));
}

TEST(NominalModel, MissingKeysKeepTheDefaultNominalModel) {
  // A partial block edits 0.8 x vehicle; the plant's own values are not the default.
  const Scenario s = parse_scenario(
      "vehicle: {mass: 10, added_mass: {Y_vdot: -5}}\n"
      "nominal_vehicle: {mass: 4}\n",
      "x.yaml");
  ASSERT_TRUE(s.loop.nominal_vehicle.has_value());
  VehicleParameters expected = scaled(s.loop.plant, 0.8);
  expected.mass = 4;
  expect_same(*s.loop.nominal_vehicle, expected, "nominal_vehicle");
  // An empty block is 0.8 x vehicle, given explicitly.
  const Scenario e = parse_scenario("nominal_vehicle:\n", "x.yaml");
  ASSERT_TRUE(e.loop.nominal_vehicle.has_value());
  expect_same(*e.loop.nominal_vehicle, scaled(VehicleParameters{}, 0.8), "empty block");
}

TEST(NominalModel, SetCreatesAndEditsTheBlock) {
  const Scenario s = default_scenario_with({"nominal_vehicle.mass=3", "vehicle.mass=6"});
  ASSERT_TRUE(s.loop.nominal_vehicle.has_value());
  EXPECT_EQ(s.loop.nominal_vehicle->mass, 3.0);
  // The other nominal keys follow the plant as resolved (after every override).
  EXPECT_EQ(s.loop.nominal_vehicle->inertia_z, 0.9 * 0.8);
  EXPECT_EQ(ClosedLoop(s.loop).nominal_model().parameters().mass, 3.0);
  const Scenario d = default_scenario_with({"nominal_vehicle.added_mass.N_rdot=-1"});
  EXPECT_EQ(d.loop.nominal_vehicle->added_mass.yaw, -1.0);
  EXPECT_EQ(d.loop.nominal_vehicle->added_mass.surge, -3.3 * 0.8);
  // A whole block as one flow value.
  const Scenario f = default_scenario_with({"nominal_vehicle={mass: 2, weight: 30}"});
  EXPECT_EQ(f.loop.nominal_vehicle->mass, 2.0);
  EXPECT_EQ(f.loop.nominal_vehicle->weight, 30.0);
  EXPECT_EQ(override_error({"nominal_vehicle.mas=5"}),
            "--set nominal_vehicle.mas=5: nominal_vehicle.mas: unknown key; did you mean 'mass'?");
  EXPECT_TRUE(contains(override_error({"nominal_vehicel.mass=5"}),
                       "--set nominal_vehicel.mass=5: nominal_vehicel: unknown key; did you mean "
                       "'nominal_vehicle'?"));
}

TEST(NominalModel, BadValuesAreRejectedWithTheirKeyAndRange) {
  EXPECT_EQ(parse_error("nominal_vehicle:\n  mass: -4\n"),
            "x.yaml:2:9: nominal_vehicle.mass: -4 is out of range; allowed: mass > 0");
  EXPECT_TRUE(contains(parse_error("nominal_vehicle:\n  linear_damping: {Y_v: 2}\n"),
                       "x.yaml:2:25: nominal_vehicle.linear_damping.Y_v: 2 is out of range; "
                       "allowed: Y_v <= 0"));
  EXPECT_TRUE(contains(parse_error("nominal_vehicle: {quadratic_damping: {N_rr: .nan}}\n"),
                       "nominal_vehicle.quadratic_damping.N_rr: '.nan' is not a finite number"));
  // A scalar names a vehicle file (docs: vehicle files).
  EXPECT_EQ(parse_error("nominal_vehicle: 0.8\n"),
            "x.yaml:1:18: nominal_vehicle: unknown vehicle '0.8'; allowed: a built-in vehicle "
            "(polaris, bluerov2_heavy), the path of a vehicle file (with a '/' or ending in "
            ".yaml), or a map of the vehicle's keys");
  EXPECT_TRUE(contains(parse_error("nominal_vehicle: {added_mass: {roll: 1}}\n"),
                       "nominal_vehicle.added_mass.roll: unknown key; allowed: X_udot"));
  EXPECT_TRUE(contains(override_error({"nominal_vehicle.weight=0"}),
                       "--set nominal_vehicle.weight=0: nominal_vehicle.weight: 0 is out of range; "
                       "allowed: weight > 0"));
}

TEST(NominalModel, NominalInertiaMustBePositive) {
  // At the nominal model's own key ...
  EXPECT_EQ(parse_error("nominal_vehicle:\n  added_mass: {Z_wdot: 5}\n"),
            "x.yaml:2:24: nominal_vehicle.added_mass.Z_wdot: 5 makes the nominal inertia m - "
            "Z_wdot = -0.92 non-positive; allowed: Z_wdot < mass (the inertia matrix M must be "
            "positive definite)");
  EXPECT_TRUE(contains(
      override_error({"nominal_vehicle.inertia_z=1", "nominal_vehicle.added_mass.N_rdot=1"}),
      "--set nominal_vehicle.added_mass.N_rdot=1: "
      "nominal_vehicle.added_mass.N_rdot: 1 makes the nominal inertia I_z - "
      "N_rdot = 0 non-positive"));
  // ... or, for an added mass the block took from 0.8 x vehicle, at the other key given.
  EXPECT_TRUE(contains(parse_error("vehicle: {mass: 7, added_mass: {X_udot: 6.9}}\n"
                                   "nominal_vehicle: {mass: 5}\n"),
                       "x.yaml:2:25: nominal_vehicle.added_mass.X_udot: 5.5200000000000005 makes "
                       "the nominal inertia m - X_udot = -0.52 non-positive"));
}

TEST(NominalModel, ConflictWithNominalScaleIsRejected) {
  EXPECT_EQ(parse_error("nominal_scale: 0.9\nnominal_vehicle: {mass: 4}\n"),
            "x.yaml:1:16: nominal_scale: 0.9 conflicts with nominal_vehicle (given at x.yaml:2:1), "
            "which is the nominal model itself; remove nominal_scale (or set it to 0.8) and give "
            "the model in nominal_vehicle, or remove nominal_vehicle; allowed: nominal_scale "
            "(model = nominal_scale x vehicle) or nominal_vehicle (the model's own values), not "
            "both");
  EXPECT_TRUE(contains(parse_error("nominal_vehicle: {mass: 4}\n", {"nominal_scale=1"}),
                       "--set nominal_scale=1: nominal_scale: 1 conflicts with nominal_vehicle "
                       "(given at x.yaml:1:1)"));
  EXPECT_TRUE(contains(override_error({"nominal_scale=0.7", "nominal_vehicle.mass=4"}),
                       "--set nominal_scale=0.7: nominal_scale: 0.7 conflicts with "
                       "nominal_vehicle (given at --set nominal_vehicle.mass=4)"));
  // The default value, written out (as in scenarios/paper.yaml), is no conflict.
  EXPECT_NO_THROW(parse_scenario("nominal_scale: 0.8\nnominal_vehicle: {mass: 4}\n", "x.yaml"));
  EXPECT_NO_THROW(load_scenario(paper_yaml_path(), {"nominal_vehicle.mass=4"}));
}

TEST(NominalModel, RoundTripsBitForBit) {
  // Without the block, to_yaml writes none.
  EXPECT_EQ(to_yaml(default_scenario()).find("nominal_vehicle"), std::string::npos);
  Scenario s = default_scenario();
  VehicleParameters n = scaled(s.loop.plant, 0.1 + 0.7);
  n.mass = 5.1 / 3.0;
  n.added_mass.heave = -0.0;
  n.linear_damping.yaw = -1e-300;
  s.loop.nominal_vehicle = n;
  const std::string text = to_yaml(s);
  EXPECT_NE(text.find("\nnominal_vehicle:\n  mass: "), std::string::npos) << text;
  const Scenario back = parse_scenario(text, "resolved.yaml");
  expect_identical(back, s);
  EXPECT_EQ(to_yaml(back), text);
  // A partial block comes back whole.
  const Scenario partial = default_scenario_with({"nominal_vehicle.mass=3"});
  expect_identical(parse_scenario(to_yaml(partial), "resolved.yaml"), partial);
}

// ---------------------------------------------------------------------------------------------
// Errors: each names the key path and where the value came from.

TEST(ScenarioErrors, YamlSyntax) {
  const std::string path = write_temp("scenario_syntax.yaml", "simulation:\n  duration: [5\n");
  const std::string e = error_of([&] { load_scenario(path); });
  EXPECT_TRUE(contains(e, path + ":3:")) << "line of the syntax error";
  EXPECT_TRUE(contains(e, "invalid YAML at line 3, column"));
}

TEST(ScenarioErrors, UnknownKeySuggestsTheClosest) {
  const std::string path = write_temp("scenario_typo.yaml", "vehicle:\n  mas: 5\n");
  EXPECT_EQ(error_of([&] { load_scenario(path); }),
            path + ":2:3: vehicle.mas: unknown key; did you mean 'mass'?");
  EXPECT_TRUE(contains(parse_error("simulaton: {}\n"), "did you mean 'simulation'?"));
  EXPECT_TRUE(contains(parse_error("controllers:\n  antsmc:\n    law: {alpah: 1}\n"),
                       "x.yaml:3:11: controllers.antsmc.law.alpah: unknown key; did you mean "
                       "'alpha'?"));
}

TEST(ScenarioErrors, UnknownKeyListsTheAllowedKeys) {
  const std::string e = parse_error("thrusters:\n  propellers: 5\n");
  EXPECT_TRUE(contains(e, "x.yaml:2:3: thrusters.propellers: unknown key; allowed: angle_deg, "));
  EXPECT_TRUE(contains(e, "saturate"));
}

TEST(ScenarioErrors, WrongType) {
  EXPECT_EQ(parse_error("simulation:\n  duration: {a: 1}\n"),
            "x.yaml:2:13: simulation.duration: expected a number, found a map");
  EXPECT_TRUE(contains(parse_error("simulation:\n  step: abc\n"),
                       "x.yaml:2:9: simulation.step: expected a number (or a fraction such as "
                       "9/7), found 'abc'"));
  EXPECT_TRUE(contains(parse_error("simulation:\n  step:\n"),
                       "x.yaml:2:3: simulation.step: expected a number, found nothing"));
  EXPECT_TRUE(contains(parse_error("thrusters:\n  saturate: yes\n"),
                       "x.yaml:2:13: thrusters.saturate: expected true or false, found 'yes'"));
  EXPECT_TRUE(contains(parse_error("vehicle: 5\n"),
                       "x.yaml:1:10: vehicle: unknown vehicle '5'; allowed: "));
  EXPECT_TRUE(contains(parse_error("vehicle: [5]\n"),
                       "x.yaml:1:10: vehicle: expected a map, found a list of 1 value"));
  EXPECT_TRUE(contains(parse_error("- 1\n- 2\n"), "expected a map of sections"));
  EXPECT_TRUE(contains(parse_error("controllers: {antsmc: {law: {gain: [1, [2], 3, 4]}}}\n"),
                       "controllers.antsmc.law.gain[1]: expected a number, found a list"));
}

TEST(ScenarioErrors, ListOfWrongLength) {
  EXPECT_EQ(parse_error("reference:\n  amplitude: [0.1, 0, 0]\n"),
            "x.yaml:2:14: reference.amplitude: expected a number or a list of 4 numbers (one per "
            "DOF), found a list of 3 values");
  EXPECT_TRUE(contains(parse_error("initial: {eta: [1, 2, 3, 4, 5]}\n"),
                       "x.yaml:1:16: initial.eta: expected a number or a list of 4"));
}

TEST(ScenarioErrors, AlphaOutOfRange) {
  const std::string path =
      write_temp("scenario_alpha.yaml", "controllers:\n  antsmc:\n    law:\n      alpha: 2.5\n");
  EXPECT_EQ(error_of([&] { load_scenario(path); }),
            path +
                ":4:14: controllers.antsmc.law.alpha: 2.5 is out of range; allowed: 1 (SMC) "
                "or 1 < alpha < 2 (a terminal surface needs alpha inside (1, 2))");
  // Per DOF, with the element named and a fraction shown with its value.
  EXPECT_EQ(parse_error("controllers: {smc: {law: {alpha: [1, 1, 9/4, 1]}}}\n"),
            "x.yaml:1:41: controllers.smc.law.alpha[2]: 9/4 = 2.25 is out of range; allowed: 1 "
            "(SMC) or 1 < alpha < 2 (a terminal surface needs alpha inside (1, 2))");
  EXPECT_TRUE(contains(parse_error("controllers: {smc: {law: {alpha: 0.9}}}\n"),
                       "controllers.smc.law.alpha: 0.9 is out of range"));
}

TEST(ScenarioErrors, StepLongerThanDuration) {
  EXPECT_EQ(parse_error("simulation:\n  duration: 1\n  step: 2\n"),
            "x.yaml:3:9: simulation.step: 2 is longer than simulation.duration = 1; allowed: 0 < "
            "step <= duration");
}

TEST(ScenarioErrors, NotAMultipleOfTheStep) {
  EXPECT_EQ(parse_error("simulation:\n  log_interval: 0.0005\n"),
            "x.yaml:2:17: simulation.log_interval: 0.0005 is not an integer multiple of "
            "simulation.step = 0.0002 (2.5 steps); allowed: an integer multiple of step (relative "
            "tolerance 1e-9), e.g. 0.0004 or 0.0006");
  EXPECT_TRUE(contains(parse_error("simulation:\n  duration: 50.0001\n"),
                       "x.yaml:2:13: simulation.duration: 50.0001 is not an integer multiple of "
                       "simulation.step"));
  EXPECT_TRUE(contains(parse_error("simulation:\n  duration: 50.0001\n"), "e.g. 50 or 50.0002"));
  // Within the relative tolerance is a multiple.
  EXPECT_NO_THROW(parse_scenario("simulation: {duration: 50.00000000001}\n", "x"));
}

TEST(ScenarioErrors, RelationsBetweenSimulationSettings) {
  EXPECT_TRUE(contains(parse_error("simulation:\n  log_interval: 0.0001\n"),
                       "x.yaml:2:17: simulation.log_interval: 0.0001 is shorter than "
                       "simulation.step = 0.0002"));
  EXPECT_TRUE(contains(parse_error("simulation:\n  log_interval: 60\n"),
                       "x.yaml:2:17: simulation.log_interval: 60 is longer than"));
  EXPECT_TRUE(contains(parse_error("simulation:\n  settling_time: 50\n"),
                       "x.yaml:2:18: simulation.settling_time: 50 is not before the end"));
  // The default settling time is located at the override that made it invalid.
  EXPECT_TRUE(contains(override_error({"simulation.duration=5"}),
                       "--set simulation.duration=5: simulation.settling_time: 10 is not before"));
}

TEST(ScenarioErrors, NonPositiveValues) {
  const struct {
    const char* yaml;
    const char* expected;
  } cases[] = {
      {"simulation:\n  step: 0\n",
       "x.yaml:2:9: simulation.step: 0 is out of range; allowed: step > 0"},
      {"simulation:\n  duration: -1\n", "x.yaml:2:13: simulation.duration: -1 is out of range"},
      {"simulation:\n  convergence_band: 0\n", "x.yaml:2:21: simulation.convergence_band: 0"},
      {"vehicle:\n  mass: 0\n", "x.yaml:2:9: vehicle.mass: 0 is out of range; allowed: mass > 0"},
      {"thrusters:\n  time_constant: 0\n",
       "x.yaml:2:18: thrusters.time_constant: 0 is out of range; allowed: time_constant > 0"},
      {"thrusters:\n  max_backward: 1\n",
       "thrusters.max_backward: 1 is out of range; allowed: "
       "max_backward < 0"},
      {"thrusters:\n  angle_deg: 90\n", "allowed: 0 < angle_deg < 90"},
      {"nominal_scale: 0\n",
       "x.yaml:1:16: nominal_scale: 0 is out of range; allowed: "
       "nominal_scale > 0"},
      {"reference: {frequency_hz: -1}\n", "reference.frequency_hz: -1 is out of range"},
      {"controllers:\n  antsmc:\n    observer:\n      gamma1: 0\n",
       "x.yaml:4:15: controllers.antsmc.observer.gamma1: 0 is out of range; allowed: gamma1 > 0"},
      {"controllers:\n  antsmc:\n    observer:\n      filter_time_constant: 0\n",
       "x.yaml:4:29: controllers.antsmc.observer.filter_time_constant: 0 is out of range"},
      {"controllers:\n  ntsmc:\n    law:\n      gain: -3\n",
       "x.yaml:4:13: controllers.ntsmc.law.gain: -3 is out of range; allowed: gain >= 0"},
      {"controllers:\n  antsmc:\n    law:\n      gain: {rate: 0}\n",
       "x.yaml:4:20: controllers.antsmc.law.gain.rate: 0 is out of range; allowed: rate > 0"},
      {"controllers:\n  antsmc:\n    observer:\n      gamma2: {leakage: -1}\n",
       "controllers.antsmc.observer.gamma2.leakage: -1 is out of range; allowed: leakage > 0"},
      {"controllers:\n  antsmc:\n    law:\n      beta: 0\n", "controllers.antsmc.law.beta: 0"},
      {"controllers:\n  antsmc:\n    law:\n      k1: -1\n", "allowed: k1 >= 0"},
      {"controllers:\n  antsmc:\n    law:\n      phi: 1\n", "allowed: 0 < phi < 1"},
      {"controllers:\n  antsmc:\n    law:\n      boundary_layer: -0.1\n",
       "allowed: boundary_layer >= 0"},
      {"vehicle:\n  quadratic_damping: {N_rr: 1.3}\n",
       "x.yaml:2:29: vehicle.quadratic_damping.N_rr: 1.3 is out of range; allowed: N_rr <= 0 "
       "(D(nu)"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.yaml);
    EXPECT_TRUE(contains(parse_error(c.yaml), c.expected));
  }
}

TEST(ScenarioErrors, TimeConstantsShorterThanTheStep) {
  EXPECT_TRUE(contains(
      parse_error("controllers:\n  smc:\n    observer: {filter_time_constant: 0.0001}\n"),
      "x.yaml:3:38: controllers.smc.observer.filter_time_constant: 0.0001 is shorter than "
      "simulation.step = 0.0002; allowed: filter_time_constant >= step (the equivalent-injection "
      "filter must be resolved by the integrator)"));
  // The default filter time constant is located at the step that made it too short.
  EXPECT_TRUE(contains(parse_error("simulation:\n  step: 0.01\n  log_interval: 0.01\n"),
                       "x.yaml:2:9: controllers.antsmc.observer.filter_time_constant: 0.005 is "
                       "shorter than simulation.step = 0.01"));
}

TEST(ScenarioErrors, InertiaMustBePositive) {
  EXPECT_TRUE(contains(parse_error("vehicle:\n  added_mass: {X_udot: 6}\n"),
                       "x.yaml:2:24: vehicle.added_mass.X_udot: 6 makes the inertia m - X_udot "
                       "= -0.9 non-positive; allowed: X_udot < mass"));
}

TEST(ScenarioErrors, NonFiniteNumbers) {
  for (const char* bad : {".nan", ".inf", "-.inf", ".NaN", "inf", "nan", "1e999", "1/0"}) {
    SCOPED_TRACE(bad);
    const std::string e =
        parse_error(std::string("simulation:\n  divergence_limit: ") + bad + "\n");
    EXPECT_TRUE(contains(e, "x.yaml:2:21: simulation.divergence_limit: '"));
    EXPECT_TRUE(contains(e, "allowed:"));
  }
  EXPECT_TRUE(contains(parse_error("simulation: {divergence_limit: 1/0}\n"), "divides by zero"));
  EXPECT_TRUE(
      contains(parse_error("simulation: {divergence_limit: 1/2/3}\n"), "expected a number"));
}

TEST(ScenarioErrors, UnknownControllerWithoutPreset) {
  const std::string path =
      write_temp("scenario_nopreset.yaml", "controllers:\n  mine:\n    law: {k1: 2}\n");
  const std::string e = error_of([&] { load_scenario(path); });
  EXPECT_TRUE(contains(e, path + ":2:3: controllers.mine: 'mine' is not a preset name and has no "
                                 "'preset' key"));
  EXPECT_TRUE(contains(e, "antsmc, ntsmc, smc, pid or open_loop"));
  EXPECT_EQ(parse_error("controllers: {mine: {preset: ntmsc}}\n"),
            "x.yaml:1:30: controllers.mine.preset: unknown preset 'ntmsc' (did you mean "
            "'ntsmc'?); allowed: antsmc, ntsmc, smc, pid, open_loop");
}

TEST(ScenarioErrors, ControllerNamesAndSet) {
  EXPECT_TRUE(contains(parse_error("controllers: {a.b: {preset: smc}}\n"),
                       "x.yaml:1:15: controllers.a.b: 'a.b' is not a valid controller name"));
  EXPECT_TRUE(
      contains(parse_error("controllers: {}\n"), "x.yaml:1:14: controllers: no controller given"));
  EXPECT_TRUE(contains(parse_error("controllers:\n"), "controllers: no controller given"));
}

TEST(ScenarioErrors, GainMapConflicts) {
  EXPECT_TRUE(contains(parse_error("controllers: {antsmc: {law: {gain: {value: 3}}}}\n"),
                       "controllers.antsmc.law.gain.value: 'value' is for a fixed gain"));
  EXPECT_TRUE(
      contains(parse_error("controllers: {ntsmc: {law: {gain: {adaptive: false, value: 1, "
                           "initial: 2}}}}\n"),
               "controllers.ntsmc.law.gain.value: a fixed gain takes 'value' or 'initial'"));
  EXPECT_TRUE(contains(parse_error("controllers: {ntsmc: {law: {gain: {adaptive: true}}}}\n"),
                       "controllers.ntsmc.law.gain: missing key 'rate'"));
}

TEST(ScenarioErrors, DuplicateKeyAndSeveralDocuments) {
  EXPECT_EQ(parse_error("vehicle:\n  mass: 5\n  mass: 6\n"),
            "x.yaml:3:3: vehicle.mass: duplicate key (first given at line 2)");
  EXPECT_TRUE(contains(parse_error("a: 1\n---\nb: 2\n"), "one YAML document"));
}

// The tree is built from the parser's events in one pass (src/scenario_yaml.cpp): aliases are
// copies counted where they are used, keys are plain names, and a syntax error anywhere in the
// stream is reported before a problem of the values in front of it.
TEST(ScenarioYaml, AliasesAreCopiesWithTheirAnchorsOrigin) {
  const Scenario s = parse_scenario("reference:\n  amplitude: [&a 0.25, *a, 1, *a]\n", "x.yaml");
  EXPECT_EQ(s.loop.reference.amplitude, v4(0.25, 0.25, 1, 0.25));
  // A whole map reused: the second use is checked like the first, at the anchor's line.
  EXPECT_TRUE(contains(parse_error("vehicle: &v {mass: -1}\nnominal_vehicle: *v\n"),
                       "x.yaml:1:20: vehicle.mass: -1 is out of range; allowed: mass > 0"));
  EXPECT_TRUE(contains(parse_error("nominal_vehicle: &v {mass: -1}\nvehicle: *v\n"),
                       "x.yaml:1:28: vehicle.mass: -1 is out of range"));
  // An alias as a key is its anchor's name.
  EXPECT_EQ(parse_error("simulation:\n  &k duration: 3\n  *k : 4\n"),
            "x.yaml:2:3: simulation.duration: duplicate key (first given at line 2)");
  // An alias inside its own node is a tree without end.
  EXPECT_TRUE(contains(parse_error("reference:\n  amplitude: &a [1, *a]\n"),
                       "reference.amplitude[1]: nested more than 32 levels deep"));
}

TEST(ScenarioYaml, KeysArePlainNames) {
  EXPECT_EQ(parse_error("simulation:\n  ? [a, b]\n  : 1\n"),
            "x.yaml:2:5: simulation: expected a key (a plain name), found a list");
  EXPECT_EQ(parse_error("simulation:\n  ? {a: 1}\n  : 1\n"),
            "x.yaml:2:5: simulation: expected a key (a plain name), found a map");
  EXPECT_TRUE(contains(parse_error("simulation:\n  : 1\n"),
                       "simulation: expected a key (a plain name), found nothing (null)"));
}

TEST(ScenarioYaml, ASyntaxErrorLaterInTheStreamComesFirst) {
  EXPECT_TRUE(contains(parse_error("vehicle:\n  mass: 5\n  mass: 6\nthrusters: [1, 2\n"),
                       "invalid YAML at line"));
  EXPECT_TRUE(
      contains(parse_error("vehicle: {mass: 5, mass: 6}\n---\n[1, 2\n"), "invalid YAML at line"));
  // Without one, the first problem in document order.
  EXPECT_EQ(parse_error("vehicle:\n  mass: 5\n  mass: 6\n  mass: 7\n"),
            "x.yaml:3:3: vehicle.mass: duplicate key (first given at line 2)");
  // An override's value: the first YAML document of it.
  EXPECT_TRUE(contains(override_error({"reference.amplitude=[1, 2"}), "invalid YAML value"));
}

TEST(ScenarioErrors, OverrideNamedInsteadOfALine) {
  EXPECT_TRUE(contains(override_error({"controllers.antsmc.law.alpha=2.5"}),
                       "--set controllers.antsmc.law.alpha=2.5: controllers.antsmc.law.alpha: 2.5 "
                       "is out of range; allowed: 1 (SMC) or 1 < alpha < 2"));
  EXPECT_EQ(override_error({"vehicle.mas=5"}),
            "--set vehicle.mas=5: vehicle.mas: unknown key; did you mean 'mass'?");
  // The same on top of a file.
  EXPECT_TRUE(contains(parse_error("vehicle: {mass: 5}\n", {"vehicle.mass=-1"}),
                       "--set vehicle.mass=-1: vehicle.mass: -1 is out of range"));
  EXPECT_TRUE(contains(override_error({"controllers.foo.law.k1=1"}),
                       "--set controllers.foo.law.k1=1: controllers.foo: 'foo' is not a preset"));
}

TEST(ScenarioErrors, BadOverrideSyntax) {
  EXPECT_EQ(override_error({"simulation.duration"}),
            "--set simulation.duration: expected KEY.PATH=VALUE, e.g. simulation.duration=5");
  EXPECT_TRUE(contains(override_error({"=5"}), "--set =5: empty key"));
  EXPECT_TRUE(contains(override_error({"simulation..duration=5"}),
                       "--set simulation..duration=5: empty name in key path"));
  EXPECT_TRUE(contains(override_error({"simulation.duration.x=1"}),
                       "--set simulation.duration.x=1: cannot set simulation.duration.x: "
                       "simulation.duration is '50', not a map"));
  EXPECT_TRUE(contains(override_error({"controllers.ntsmc.law.gain.rate=5"}),
                       "controllers.ntsmc.law.gain is '3', not a map"));
  EXPECT_TRUE(contains(override_error({"reference.amplitude=[0.1, 0"}),
                       "--set reference.amplitude=[0.1, 0: invalid YAML value"));
  EXPECT_TRUE(contains(override_error({"simulation.duration="}),
                       "--set simulation.duration=: simulation.duration: expected a number"));
}

TEST(ScenarioErrors, DidYouMeanForOtherNames) {
  const std::vector<std::string> names = {"antsmc", "ntsmc", "smc"};
  EXPECT_EQ(did_you_mean("antsmx", names), "; did you mean 'antsmc'?");
  EXPECT_EQ(did_you_mean("SMC", names), "; did you mean 'smc'?");
  EXPECT_EQ(did_you_mean("pid", names), "; allowed: antsmc, ntsmc, smc");
  EXPECT_EQ(did_you_mean("pid", {}), "");
}

TEST(ScenarioErrors, MissingFile) {
  const std::string path = testing::TempDir() + "no_such_scenario.yaml";
  EXPECT_EQ(error_of([&] { load_scenario(path); }),
            "cannot read scenario '" + path + "': No such file or directory");
}

// ---------------------------------------------------------------------------------------------
// The sensor block: the paper's sensor is ideal; values, broadcast lists, the seed, relations
// to the step, round trips and overrides.

TEST(SensorBlock, PaperScenarioHasTheIdealSensor) {
  EXPECT_TRUE(default_scenario().loop.sensor.ideal());
  EXPECT_TRUE(parse_scenario(std::string(default_scenario_yaml()), "paper").loop.sensor.ideal());
  EXPECT_TRUE(parse_scenario("", "empty").loop.sensor.ideal());
  EXPECT_EQ(default_scenario().loop.sensor.seed, 1u);
}

TEST(SensorBlock, ReadsEveryKeyAndBroadcastsScalars) {
  const Scenario s = parse_scenario(
      "sensor:\n"
      "  noise_std: [0.01, 0.01, 0.005, 0.002]\n"
      "  bias: 0.1\n"
      "  quantization: [0.001, 0.001, 1/1000, 0]\n"
      "  rate_hz: 10\n"
      "  latency: 0.2\n"
      "  seed: 18446744073709551615\n",
      "x.yaml");
  const SensorParameters& p = s.loop.sensor;
  EXPECT_EQ(p.noise_std, v4(0.01, 0.01, 0.005, 0.002));
  EXPECT_EQ(p.bias, all(0.1));
  EXPECT_EQ(p.quantization, v4(0.001, 0.001, 1.0 / 1000.0, 0));
  EXPECT_EQ(p.rate_hz, 10.0);
  EXPECT_EQ(p.latency, 0.2);
  EXPECT_EQ(p.seed, 18446744073709551615u);
  EXPECT_FALSE(p.ideal());
  // Missing keys keep the ideal sensor's values.
  const SensorParameters q = parse_scenario("sensor: {bias: -0.5}\n", "x").loop.sensor;
  EXPECT_EQ(q.bias, all(-0.5));
  EXPECT_EQ(q.noise_std, all(0.0));
  EXPECT_EQ(q.rate_hz, 0.0);
  EXPECT_EQ(q.seed, 1u);
}

TEST(SensorBlock, RejectsBadValuesWithLocationAndRange) {
  EXPECT_EQ(parse_error("sensor:\n  noise_std: [0.01, -1, 0, 0]\n"),
            "x.yaml:2:21: sensor.noise_std[1]: -1 is out of range; allowed: noise_std >= 0");
  EXPECT_EQ(parse_error("sensor:\n  quantization: -0.001\n"),
            "x.yaml:2:17: sensor.quantization: -0.001 is out of range; allowed: quantization >= 0");
  EXPECT_EQ(parse_error("sensor:\n  latency: -1\n"),
            "x.yaml:2:12: sensor.latency: -1 is out of range; allowed: latency >= 0");
  EXPECT_EQ(parse_error("sensor:\n  bias: .nan\n"),
            "x.yaml:2:9: sensor.bias: '.nan' is not a finite number; allowed: a finite number");
  EXPECT_EQ(parse_error("sensor:\n  noise_std: [0, 0, 0]\n"),
            "x.yaml:2:14: sensor.noise_std: expected a number or a list of 4 numbers (one per "
            "DOF), found a list of 3 values");
  EXPECT_EQ(parse_error("sensor:\n  nois_std: 0.1\n"),
            "x.yaml:2:3: sensor.nois_std: unknown key; did you mean 'noise_std'?");
  EXPECT_EQ(parse_error("sensr: {}\n"), "x.yaml:1:1: sensr: unknown key; did you mean 'sensor'?");
  EXPECT_EQ(parse_error("sensor: 5\n"), "x.yaml:1:9: sensor: expected a map, found '5'");
}

TEST(SensorBlock, SeedIsAnUnsignedInteger) {
  constexpr const char* kAllowed = "; allowed: an integer 0 <= seed <= 18446744073709551615";
  EXPECT_EQ(parse_scenario("sensor: {seed: 0}\n", "x").loop.sensor.seed, 0u);
  EXPECT_EQ(parse_scenario("sensor: {seed: +42}\n", "x").loop.sensor.seed, 42u);
  EXPECT_EQ(parse_error("sensor:\n  seed: -1\n"),
            std::string("x.yaml:2:9: sensor.seed: expected an integer, found '-1'") + kAllowed);
  EXPECT_EQ(parse_error("sensor:\n  seed: 1.5\n"),
            std::string("x.yaml:2:9: sensor.seed: expected an integer, found '1.5'") + kAllowed);
  EXPECT_EQ(parse_error("sensor:\n  seed: [1]\n"),
            std::string("x.yaml:2:9: sensor.seed: expected an integer, found a list of 1 value") +
                kAllowed);
  EXPECT_EQ(
      parse_error("sensor:\n  seed: 18446744073709551616\n"),
      std::string("x.yaml:2:9: sensor.seed: '18446744073709551616' is out of range") + kAllowed);
}

TEST(SensorBlock, RateAndLatencyMustFitTheStep) {
  EXPECT_EQ(parse_error("sensor:\n  latency: 0.00025\n"),
            "x.yaml:2:12: sensor.latency: 0.00025 is not an integer multiple of simulation.step = "
            "0.0002 (1.25 steps); allowed: an integer multiple of simulation.step (relative "
            "tolerance 1e-9), e.g. 0.0002 or 0.0004");
  EXPECT_EQ(parse_error("sensor:\n  rate_hz: 300\n"),
            "x.yaml:2:12: sensor.rate_hz: 300 Hz has a period 1 / rate_hz of 16.6666666667 steps "
            "of simulation.step = 0.0002, not a whole number; allowed: 0 (a sample every plant "
            "step) or 1 / (n simulation.step) for an integer n >= 1 (relative tolerance 1e-9), "
            "e.g. 294.117647059 or 312.5");
  EXPECT_TRUE(contains(parse_error("sensor:\n  rate_hz: 10000\n"),
                       "x.yaml:2:12: sensor.rate_hz: 10000 is faster than one sample per "
                       "simulation.step = 0.0002 (5000 Hz)"));
  EXPECT_TRUE(contains(parse_error("sensor:\n  latency: 0.5\n"),
                       "x.yaml:2:12: sensor.latency: 0.5 s keeps 2501 samples in flight"));
  // A rate that fits one step and not another: located at the step the user changed.
  // (1250 Hz is 4 steps of 0.2 ms, 1.6 of 0.5 ms.)
  EXPECT_TRUE(contains(parse_error("sensor: {rate_hz: 1250}\n", {"simulation.step=0.0005"}),
                       "x.yaml:1:19: sensor.rate_hz: 1250 Hz has a period"));
  EXPECT_TRUE(contains(override_error({"simulation.step=0.0005", "sensor.latency=0.0012"}),
                       "--set sensor.latency=0.0012: sensor.latency: 0.0012 is not an integer "
                       "multiple of simulation.step = 0.0005"));
  EXPECT_TRUE(contains(override_error({"sensor.rate_hz=1250", "simulation.step=0.0005"}),
                       "--set sensor.rate_hz=1250: sensor.rate_hz:"));
  EXPECT_NO_THROW(parse_scenario("sensor: {rate_hz: 10, latency: 0.3}\n", "x"));
  EXPECT_NO_THROW(parse_scenario("sensor: {rate_hz: 5000, latency: 0.0006}\n", "x"));
}

TEST(SensorBlock, SetOverridesEachKey) {
  const Scenario s = default_scenario_with({"sensor.noise_std=[0.1, 0, 0, 0]", "sensor.bias=1/3",
                                            "sensor.quantization=0.01", "sensor.rate_hz=250",
                                            "sensor.latency=0.04", "sensor.seed=7"});
  const SensorParameters& p = s.loop.sensor;
  EXPECT_EQ(p.noise_std, v4(0.1, 0, 0, 0));
  EXPECT_EQ(p.bias, all(1.0 / 3.0));
  EXPECT_EQ(p.quantization, all(0.01));
  EXPECT_EQ(p.rate_hz, 250.0);
  EXPECT_EQ(p.latency, 0.04);
  EXPECT_EQ(p.seed, 7u);
  // On a file without a sensor block, --set creates it.
  EXPECT_EQ(parse_scenario("nominal_scale: 1\n", "x", {"sensor.latency=0.002"}).loop.sensor.latency,
            0.002);
}

TEST(SensorBlock, RoundTripsBitForBit) {
  Scenario s = default_scenario();
  // Always written, the ideal sensor too.
  EXPECT_TRUE(contains(to_yaml(s),
                       "\nsensor:\n  noise_std: 0\n  bias: 0\n  quantization: 0\n"
                       "  rate_hz: 0\n  latency: 0\n  seed: 1\n"));
  SensorParameters& p = s.loop.sensor;
  p.noise_std = v4(0.1 + 0.2, 1.0 / 3.0, 0, 1e-7);
  p.bias = v4(-0.0, 0.0, -1.0 / 7.0, 1e-310);
  p.quantization = all(0.001 + 0.002);
  p.rate_hz = 1.0 / (3.0 * s.simulation.step);
  p.latency = 17 * s.simulation.step;
  p.seed = 18446744073709551615u;
  const std::string text = to_yaml(s);
  const Scenario back = parse_scenario(text, "resolved.yaml");
  expect_identical(back, s);
  EXPECT_EQ(to_yaml(back), text);
}

// Sampled-data controllers: controllers.NAME.rate_hz, substeps and integrator.

TEST(Sampling, AbsentIsContinuous) {
  for (const NamedController& c : default_scenario().controllers) {
    EXPECT_FALSE(c.sampling.sampled()) << c.name;
    EXPECT_EQ(c.sampling.substeps, 0);
  }
  // No controller is written with a rate (the sensor block's own rate_hz comes before).
  const std::string yaml = to_yaml(default_scenario());
  EXPECT_EQ(yaml.find("rate_hz", yaml.find("\ncontrollers:")), std::string::npos);
}

TEST(Sampling, ParsedFromTheFileAndFromSet) {
  const Scenario s = parse_scenario(
      "controllers:\n  antsmc: {rate_hz: 100, substeps: 25, integrator: euler}\n", "x");
  EXPECT_EQ(s.controllers[0].sampling.rate_hz, 100.0);
  EXPECT_EQ(s.controllers[0].sampling.substeps, 25);
  EXPECT_EQ(s.controllers[0].sampling.integrator, Integrator::euler);
  const Scenario o = default_scenario_with({"controllers.ntsmc.rate_hz=50"});
  EXPECT_FALSE(o.find("antsmc")->sampling.sampled());
  EXPECT_EQ(o.find("ntsmc")->sampling.rate_hz, 50.0);
  EXPECT_EQ(o.find("ntsmc")->sampling.substeps, 0);  // period / step
  EXPECT_EQ(o.find("ntsmc")->sampling.integrator, Integrator::rk4);
  const Scenario e =
      default_scenario_with({"controllers.smc.rate_hz=100", "controllers.smc.integrator=euler"});
  EXPECT_EQ(e.find("smc")->sampling.integrator, Integrator::euler);
}

TEST(Sampling, EulersDefaultSubstepsAreEven) {
  // period / step, plus one when odd (docs/kernel.md: an odd Euler count chatters).
  const Scenario s =
      default_scenario_with({"controllers.antsmc.rate_hz=200",
                             "controllers.antsmc.integrator=euler", "controllers.ntsmc.rate_hz=200",
                             "controllers.smc.rate_hz=100", "controllers.smc.integrator=euler"});
  EXPECT_EQ(s.find("antsmc")->sampling.resolved_substeps(s.simulation.step), 26);
  EXPECT_EQ(s.find("ntsmc")->sampling.resolved_substeps(s.simulation.step), 25);  // RK4
  EXPECT_EQ(s.find("smc")->sampling.resolved_substeps(s.simulation.step), 50);
  EXPECT_TRUE(contains(to_yaml(s), "    rate_hz: 200\n    substeps: 26\n    integrator: euler\n"));
  // Given explicitly, an odd count is the user's choice.
  const Scenario odd = default_scenario_with({"controllers.antsmc.rate_hz=200",
                                              "controllers.antsmc.integrator=euler",
                                              "controllers.antsmc.substeps=25"});
  EXPECT_EQ(odd.find("antsmc")->sampling.resolved_substeps(odd.simulation.step), 25);
}

TEST(Sampling, RoundTripsWithSubstepsResolved) {
  const Scenario s =
      default_scenario_with({"controllers.antsmc.rate_hz=200", "controllers.smc.rate_hz=20",
                             "controllers.smc.substeps=20", "controllers.smc.integrator=euler"});
  const std::string text = to_yaml(s);
  EXPECT_TRUE(contains(text, "    rate_hz: 200\n    substeps: 25\n    integrator: rk4\n")) << text;
  EXPECT_TRUE(contains(text, "    rate_hz: 20\n    substeps: 20\n    integrator: euler\n")) << text;
  const Scenario back = parse_scenario(text, "resolved.yaml");
  EXPECT_EQ(back.find("antsmc")->sampling.substeps, 25);
  EXPECT_EQ(back.find("smc")->sampling.integrator, Integrator::euler);
  EXPECT_EQ(to_yaml(back), text);
  EXPECT_FALSE(back.find("ntsmc")->sampling.sampled());
}

TEST(Sampling, PeriodMustBeAWholeNumberOfSteps) {
  EXPECT_EQ(parse_error("controllers:\n  antsmc: {rate_hz: 300}\n"),
            "x.yaml:2:21: controllers.antsmc.rate_hz: 300 Hz has a period of 16.6666666667 steps "
            "of simulation.step = 0.0002; allowed: 1 / rate_hz an integer multiple of "
            "simulation.step (rate_hz <= 5000); nearest: 312.5 or 294.117647059");
  EXPECT_TRUE(contains(parse_error("controllers:\n  antsmc: {rate_hz: 6000}\n"), "nearest: 5000"));
  EXPECT_TRUE(contains(override_error({"controllers.antsmc.rate_hz=300"}),
                       "--set controllers.antsmc.rate_hz=300: controllers.antsmc.rate_hz: 300 Hz"));
  EXPECT_NO_THROW(default_scenario_with({"controllers.antsmc.rate_hz=5000"}));
  EXPECT_NO_THROW(default_scenario_with({"controllers.antsmc.rate_hz=312.5"}));
}

TEST(Sampling, BadValuesAreRejected) {
  EXPECT_TRUE(contains(parse_error("controllers:\n  antsmc: {rate_hz: 0}\n"),
                       "controllers.antsmc.rate_hz: 0 is out of range; allowed: rate_hz > 0"));
  EXPECT_TRUE(contains(parse_error("controllers:\n  antsmc: {rate_hz: 100, substeps: 2.5}\n"),
                       "allowed: an integer, 1 <= substeps <= 100000"));
  EXPECT_TRUE(contains(parse_error("controllers:\n  antsmc: {substeps: 10}\n"),
                       "substeps is given without rate_hz"));
  // 20 Hz with 5 sub-steps: 10 ms, longer than T_f = 5 ms.
  EXPECT_TRUE(contains(parse_error("controllers:\n  antsmc: {rate_hz: 20, substeps: 5}\n"),
                       "controllers.antsmc.substeps: 5 sub-steps of the period 0.05 s are 0.01 s "
                       "long, more than observer.filter_time_constant = 0.005"));
  // 0.01 Hz: 500000 steps per period, too many default sub-steps; explicit ones are fine.
  EXPECT_TRUE(contains(parse_error("controllers:\n  antsmc: {rate_hz: 0.01}\n"),
                       "allowed: at most 100000 sub-steps"));
  EXPECT_NO_THROW(
      parse_scenario("controllers:\n  antsmc: {rate_hz: 0.01, substeps: 20000}\n", "x"));
  EXPECT_TRUE(contains(parse_error("controllers:\n  antsmc: {rate_hz: 100, sub_steps: 2}\n"),
                       "did you mean 'substeps'?"));
  EXPECT_EQ(parse_error("controllers:\n  antsmc: {rate_hz: 100, integrator: eluer}\n"),
            "x.yaml:2:38: controllers.antsmc.integrator: unknown integrator 'eluer' (did you mean "
            "'euler'?); allowed: rk4, euler");
  EXPECT_TRUE(
      contains(parse_error("controllers:\n  antsmc: {rate_hz: 100, integrator: [rk4]}\n"),
               "controllers.antsmc.integrator: expected the name of an integrator, found a"));
  EXPECT_TRUE(contains(parse_error("controllers:\n  antsmc: {integrator: euler}\n"),
                       "integrator is given without rate_hz"));
}

// ---------------------------------------------------------------------------------------------
// Thruster layouts (thrusters.layout) and vehicle files (vehicle: NAME_OR_PATH).

// Five thrusters that actuate the four DOF: four vectored horizontal ones and a vertical one.
const std::string kLayout =
    "thrusters:\n"
    "  max_forward: 2\n"
    "  layout:\n"
    "    - {name: fl, position: [0.2, -0.1, 0], direction: [1, 1, 0]}\n"
    "    - {name: fr, position: [0.2, 0.1, 0], direction: [1, -1, 0], max_forward: 3}\n"
    "    - {name: rl, position: [-0.2, -0.1, 0], direction: [1, -1, 0]}\n"
    "    - {name: rr, position: [-0.2, 0.1, 0], direction: [1, 1, 0], time_constant: 0.3}\n"
    "    - {name: v, position: [0, 0, 0.05], direction: [0, 0, 1], max_backward: -1}\n";

// The layout of kLayout with thruster `i`'s map replaced by `entry`.
std::string layout_with(int i, const std::string& entry) {
  std::stringstream in(kLayout);
  std::string out;
  int item = -1;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("    - ", 0) == 0 && ++item == i) line = "    - " + entry;
    out += line + "\n";
  }
  return out;
}

bool within_one_ulp(double a, double b) {
  return a == b || std::nextafter(a, b) == b;
}

TEST(ThrusterLayout, IsReadWithTheSectionsLimitsAsDefaults) {
  const Scenario s = parse_scenario(kLayout, "x.yaml");
  const ThrusterParameters& t = s.loop.thrusters;
  ASSERT_EQ(t.layout.size(), 5u);
  EXPECT_EQ(t.layout[0].name, "fl");
  EXPECT_EQ(t.layout[0].position, Vec3(0.2, -0.1, 0.0));
  EXPECT_EQ(t.layout[0].direction, Vec3(1.0, 1.0, 0.0));  // as given; resolved_layout() normalizes
  EXPECT_EQ(t.layout[0].max_forward, 2.0);                // the section's
  EXPECT_EQ(t.layout[1].max_forward, 3.0);                // its own
  EXPECT_EQ(t.layout[0].max_backward, -3.2);              // the paper's, through the section
  EXPECT_EQ(t.layout[4].max_backward, -1.0);
  EXPECT_EQ(t.layout[3].time_constant, 0.3);
  EXPECT_EQ(t.layout[2].time_constant, 0.2);
  const Thrusters thrusters(t);
  EXPECT_EQ(thrusters.count(), 5);
  const double h = std::sqrt(0.5);
  EXPECT_NEAR(thrusters.allocation_matrix()(0, 0), h, 1e-15);
  EXPECT_NEAR(thrusters.allocation_matrix()(3, 0), 0.2 * h + 0.1 * h, 1e-15);  // r_x d_y - r_y d_x
  EXPECT_EQ(thrusters.allocation_matrix().col(5), Vec4::Zero());
}

// The paper's shortcut and the same five thrusters written as a list (resolved_layout(), as
// to_yaml writes them) give the same B to 1 ulp.
TEST(ThrusterLayout, ThePapersShortcutAsAnExplicitListGivesTheSameB) {
  Scenario explicit_list = default_scenario();
  explicit_list.loop.thrusters.layout = resolved_layout(explicit_list.loop.thrusters);
  const std::string text = to_yaml(explicit_list);
  EXPECT_TRUE(contains(text, "layout:"));
  EXPECT_FALSE(contains(text, "angle_deg"));  // not written next to a layout
  const Scenario read = parse_scenario(text, "explicit.yaml");
  ASSERT_EQ(read.loop.thrusters.layout.size(), 5u);
  const AllocationMatrix b = Thrusters(default_scenario().loop.thrusters).allocation_matrix();
  const AllocationMatrix c = Thrusters(read.loop.thrusters).allocation_matrix();
  for (int i = 0; i < kDof; ++i) {
    for (int j = 0; j < kMaxThrusters; ++j) {
      EXPECT_TRUE(within_one_ulp(b(i, j), c(i, j)))
          << "B(" << i << ", " << j << "): " << b(i, j) << " vs " << c(i, j);
    }
  }
  const Thrusters paper(default_scenario().loop.thrusters);
  const Thrusters list(read.loop.thrusters);
  EXPECT_EQ(paper.lower_limits(), list.lower_limits());
  EXPECT_EQ(paper.upper_limits(), list.upper_limits());
}

// The layout example that scenarios/paper.yaml gives in comments is a valid layout.
TEST(ThrusterLayout, ThePaperFilesCommentedExampleParses) {
  std::stringstream in{std::string(default_scenario_yaml())};
  std::string text;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("  angle_deg:", 0) == 0 || line.rfind("  lever_arm:", 0) == 0) continue;
    if (line.rfind("  # layout:", 0) == 0 || line.rfind("  #   - {name:", 0) == 0) {
      line.erase(2, 2);
    }
    text += line + "\n";
  }
  const Scenario s = parse_scenario(text, "uncommented.yaml");
  ASSERT_EQ(s.loop.thrusters.layout.size(), 5u);
  EXPECT_EQ(s.loop.thrusters.layout[4].max_backward, -1.6);
  EXPECT_EQ(Thrusters(s.loop.thrusters).count(), 5);
}

// Same B to the bit, so the same run: the paper's shortcut and its five thrusters as the list
// that to_yaml writes (resolved_layout()) log the same CSV bytes.
TEST(ThrusterLayout, ThePapersShortcutAsTheWrittenListRunsBitForBit) {
  class Rows final : public LogSink {
   public:
    std::string text;
    void write(const LogRow& row) override { append_csv_row(text, row); }
  };
  const Scenario paper =
      default_scenario_with({"simulation.duration=2", "simulation.settling_time=1"});
  Scenario list = paper;
  list.loop.thrusters.layout = resolved_layout(paper.loop.thrusters);
  list = parse_scenario(to_yaml(list), "list.yaml");
  ASSERT_EQ(list.loop.thrusters.layout.size(), 5u);
  for (const NamedController& c : paper.controllers) {
    SCOPED_TRACE(c.name);
    Rows a, b;
    (void)simulate(ClosedLoop(paper.loop_for(c)), paper.initial, paper.simulation, &a);
    (void)simulate(ClosedLoop(list.loop_for(c)), list.initial, list.simulation, &b);
    EXPECT_GT(a.text.size(), 100000u);
    EXPECT_TRUE(a.text == b.text);
  }
}

TEST(ThrusterLayout, RoundTripsBitForBit) {
  Scenario s =
      parse_scenario(kLayout, "x.yaml", {"thrusters.layout.fl.position=[0.1/3, -1/7, 2e-3]"});
  EXPECT_EQ(s.loop.thrusters.layout[0].position[0], 0.1 / 3);
  const std::string text = to_yaml(s);
  expect_identical(parse_scenario(text, "resolved.yaml"), s);
  EXPECT_EQ(to_yaml(parse_scenario(text, "resolved.yaml")), text);
}

TEST(ThrusterLayout, BadInputIsRefusedWithFileLineKeyAndReason) {
  std::string thirteen = "thrusters:\n  layout:\n";
  for (int i = 0; i < 13; ++i) {
    thirteen +=
        "    - {name: t" + std::to_string(i) + ", position: [0, 0, 0], direction: [1, 0, 0]}\n";
  }
  const struct {
    std::string yaml;
    std::string expected;
  } cases[] = {
      {"thrusters:\n  layout: []\n",
       "x.yaml:2:11: thrusters.layout: no thrusters; allowed: 1 to 12 thrusters"},
      {thirteen, "x.yaml:3:5: thrusters.layout: 13 thrusters; allowed: 1 to 12 thrusters"},
      {layout_with(2, "{name: fl, position: [-0.2, -0.1, 0], direction: [1, -1, 0]}"),
       "x.yaml:6:14: thrusters.layout[2].name: 'fl' is also thruster 0's name"},
      {layout_with(2, "{name: rl, position: [-0.2, -0.1, 0], direction: [0, 0, 0]}"),
       "x.yaml:6:56: thrusters.layout[2].direction: the zero vector has no direction; allowed: "},
      {layout_with(4, "{name: v, position: [0, 0, 0], direction: [1, 0, 0]}"),
       "x.yaml:4:5: thrusters.layout: B does not have rank 4: heave (Z) cannot be actuated "
       "(its row of B is zero: no thruster acts along it); allowed: "},
      {layout_with(0, "{name: fl, position: [0, 0, 0], direction: [1, 0, 0], max_forward: 0}"),
       "x.yaml:4:74: thrusters.layout[0].max_forward: 0 is out of range; allowed: max_forward > "
       "0"},
      {layout_with(0, "{name: fl, position: [0, 0, 0], direction: [1, 0, 0], max_backward: 0}"),
       "thrusters.layout[0].max_backward: 0 is out of range; allowed: max_backward < 0"},
      {"thrusters:\n  angle_deg: 20\n" + kLayout.substr(11),
       "x.yaml:2:3: thrusters.angle_deg: describes the paper's five thrusters of eq. (7) and "
       "means nothing with a layout (given at x.yaml:4:3); remove it; allowed: angle_deg and "
       "lever_arm without a layout, or a layout without them"},
      {layout_with(1, "{name: fr, position: [0, 0, 0]}"),
       "x.yaml:5:7: thrusters.layout[1].direction: not given (every thruster of a layout gives "
       "its name, position and direction)"},
      {layout_with(1, "{name: fr, position: [0, 0], direction: [1, 0, 0]}"),
       "thrusters.layout[1].position: expected a list of 3 numbers [x, y, z], found a list of 2"},
      {layout_with(1, "{name: fr, position: [0, 0, 0], direction: [1, 0, 0], lag: 1}"),
       "thrusters.layout[1].lag: unknown key"},
      {layout_with(1, "{name: 'f r', position: [0, 0, 0], direction: [1, 0, 0]}"),
       "thrusters.layout[1].name: 'f r' is not a valid name"},
      {layout_with(3, "{name: rr, position: [0, 0, 0], direction: [1, 1, 0], time_constant: 1e-4}"),
       "thrusters.layout[3].time_constant: 0.0001 is shorter than simulation.step = 0.0002"},
      {"thrusters:\n  layout: {name: a}\n",
       "x.yaml:2:11: thrusters.layout: expected a list of thrusters, found a map"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.yaml);
    EXPECT_TRUE(contains(parse_error(c.yaml), c.expected));
  }
  // A section time constant shorter than the step is located where the thruster took it.
  EXPECT_TRUE(contains(parse_error(kLayout + "  time_constant: 1e-4\n"),
                       "x.yaml:9:18: thrusters.layout[0].time_constant: 0.0001 is shorter than "
                       "simulation.step = 0.0002"));
}

TEST(ThrusterLayout, SetNamesAThrusterByItsName) {
  const Scenario s = parse_scenario(kLayout, "x.yaml", {"thrusters.layout.rl.max_forward=5"});
  EXPECT_EQ(s.loop.thrusters.layout[2].max_forward, 5.0);
  EXPECT_EQ(s.loop.thrusters.layout[0].max_forward, 2.0);
  EXPECT_EQ(parse_error(kLayout, {"thrusters.layout.vv.max_forward=5"}),
            "--set thrusters.layout.vv.max_forward=5: cannot set thrusters.layout.vv.max_forward: "
            "thrusters.layout has no item named 'vv'; did you mean 'v'?");
  EXPECT_TRUE(contains(parse_error(kLayout, {"thrusters.layout.rl={name: x}"}),
                       "cannot set thrusters.layout.rl whole"));
  EXPECT_EQ(parse_error(kLayout, {"thrusters.layout.rl.max_forward=-1"}),
            "--set thrusters.layout.rl.max_forward=-1: thrusters.layout[2].max_forward: -1 is out "
            "of range; allowed: max_forward > 0");
  // The whole list from the command line, on the paper's scenario (whose angle_deg and lever_arm
  // are the built-in default's, not the user's).
  const Scenario four = default_scenario_with(
      {"thrusters.layout=[{name: a, position: [0, 0, 0], direction: [1, 0, 0]}, {name: b, "
       "position: [0, 0, 0], direction: [0, 1, 0]}, {name: c, position: [0, 0, 0], direction: "
       "[0, 0, 1]}, {name: d, position: [1, 0, 0], direction: [0, 1, 0]}]"});
  ASSERT_EQ(four.loop.thrusters.layout.size(), 4u);
  EXPECT_EQ(Thrusters(four.loop.thrusters).allocation_matrix()(3, 3), 1.0);
}

// One rule set: the kernel refuses the layouts the reader refuses.
TEST(ThrusterLayout, TheKernelsValidateUsesLayoutProblem) {
  SampledControllerParameters p;
  p.thrusters.layout = parse_scenario(kLayout, "x.yaml").loop.thrusters.layout;
  EXPECT_NO_THROW(validate(p));
  p.thrusters.layout[2].direction = Vec3::Zero();
  try {
    validate(p);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(),
                         "thrusters.layout[2].direction: the zero vector has no "
                         "direction"));
  }
}

TEST(VehicleFile, PolarisIsThePapersVehicle) {
  expect_identical(parse_scenario("vehicle: polaris\n", "x.yaml"), default_scenario());
  expect_identical(default_scenario_with({"vehicle=polaris"}), default_scenario());
  const Scenario nominal = parse_scenario("nominal_vehicle: polaris\n", "x.yaml");
  ASSERT_TRUE(nominal.loop.nominal_vehicle.has_value());
  expect_same(*nominal.loop.nominal_vehicle, default_scenario().loop.plant, "nominal_vehicle");
}

TEST(VehicleFile, BuiltInVehiclesAreListedAndParse) {
  EXPECT_EQ(builtin_vehicle_names(), (std::vector<std::string>{"polaris", "bluerov2_heavy"}));
  for (const std::string& name : builtin_vehicle_names()) {
    SCOPED_TRACE(name);
    const std::string path = source_path("vehicles/" + name + ".yaml");
    ASSERT_FALSE(path.empty());
    EXPECT_EQ(read_text(path), std::string(builtin_vehicle_yaml(name))) << "re-run CMake";
    EXPECT_NO_THROW(default_scenario_with({"vehicle=" + name}));
  }
  EXPECT_EQ(builtin_vehicle_yaml("nautilus"), "");
}

TEST(VehicleFile, ScenarioKeysAndOverridesApplyOnTopOfTheFile) {
  const Scenario heavy = parse_scenario("vehicle: bluerov2_heavy\nthrusters: {saturate: false}\n",
                                        "x.yaml", {"vehicle.mass=14"});
  EXPECT_EQ(heavy.loop.plant.mass, 14.0);
  EXPECT_EQ(heavy.loop.plant.inertia_z, 0.37);
  EXPECT_EQ(heavy.loop.thrusters.layout.size(), 8u);
  EXPECT_FALSE(heavy.loop.thrusters.saturate);
  // --set vehicle=... replaces the sections at once, so that later overrides edit that vehicle.
  const Scenario set = default_scenario_with(
      {"vehicle=bluerov2_heavy", "thrusters.layout.front_left_horizontal.max_forward=20"});
  EXPECT_EQ(set.loop.thrusters.layout[1].max_forward, 20.0);
  EXPECT_EQ(set.loop.thrusters.layout[0].max_forward, heavy.loop.thrusters.layout[0].max_forward);
  // A vehicle named in the file, another one by --set: the file's thrusters keys still apply.
  const Scenario both = parse_scenario("vehicle: bluerov2_heavy\nthrusters: {saturate: false}\n",
                                       "x.yaml", {"vehicle=polaris"});
  EXPECT_TRUE(both.loop.thrusters.layout.empty());
  EXPECT_FALSE(both.loop.thrusters.saturate);
  // The resolved scenario is a plain scenario file.
  expect_identical(parse_scenario(to_yaml(heavy), "resolved.yaml"), heavy);
}

TEST(VehicleFile, APathIsRelativeToTheScenarioFile) {
  const std::string dir = testing::TempDir() + "vehicle_path/";
  std::filesystem::create_directories(dir + "boats");
  std::ofstream(dir + "boats/mine.yaml", std::ios::binary)
      << std::string(builtin_vehicle_yaml("bluerov2_heavy"));
  std::ofstream(dir + "s.yaml", std::ios::binary) << "vehicle: boats/mine.yaml\n";
  const Scenario s = load_scenario(dir + "s.yaml");
  EXPECT_EQ(s.loop.thrusters.layout.size(), 8u);
  expect_identical(s, default_scenario_with({"vehicle=bluerov2_heavy"}));
  // Without '/', a name ending in .yaml is a path too (here: none in the scenario's directory).
  std::ofstream(dir + "t.yaml", std::ios::binary) << "nominal_vehicle: mine.yaml\n";
  EXPECT_TRUE(contains(error_of([&] { load_scenario(dir + "t.yaml"); }),
                       dir + "t.yaml:1:18: nominal_vehicle: cannot read vehicle file '" + dir +
                           "mine.yaml': No such file or directory"));
}

TEST(VehicleFile, ErrorsNameTheVehicleFileAndLine) {
  EXPECT_EQ(parse_error("vehicle: polaros\n"),
            "x.yaml:1:10: vehicle: unknown vehicle 'polaros' (did you mean 'polaris'?); allowed: "
            "a built-in vehicle (polaris, bluerov2_heavy), the path of a vehicle file (with a "
            "'/' or ending in .yaml), or a map of the vehicle's keys");
  EXPECT_TRUE(contains(override_error({"vehicle=bluerov"}),
                       "--set vehicle=bluerov: vehicle: unknown vehicle 'bluerov' (did you mean "
                       "'bluerov2_heavy'?)"));
  const std::string dir = testing::TempDir() + "vehicle_errors/";
  std::filesystem::create_directories(dir);
  std::string text(builtin_vehicle_yaml("polaris"));
  const std::string mass = "mass: 5.1";
  const std::size_t at = text.find(mass);
  ASSERT_NE(at, std::string::npos);
  const int line = static_cast<int>(std::count(text.begin(), text.begin() + at, '\n')) + 1;
  const int column = static_cast<int>(at - text.rfind('\n', at)) + 6;
  std::ofstream(dir + "bad.yaml", std::ios::binary) << text.replace(at, mass.size(), "mass: -1");
  EXPECT_EQ(parse_error("vehicle: " + dir + "bad.yaml\n"),
            dir + "bad.yaml:" + std::to_string(line) + ":" + std::to_string(column) +
                ": vehicle.mass: -1 is out of range; allowed: mass > 0");
  std::ofstream(dir + "partial.yaml", std::ios::binary)
      << "vehicle: {mass: 3}\nthrusters: {angle_deg: 30}\n";
  EXPECT_TRUE(contains(parse_error("vehicle: " + dir + "partial.yaml\n"),
                       dir + "partial.yaml:1:1: vehicle: a vehicle file gives every key; missing: "
                             "vehicle.weight, vehicle.buoyancy"));
  // With a layout, a thruster's limits come from the section or from the thruster.
  const std::string polaris(builtin_vehicle_yaml("polaris"));
  const std::string vehicle = polaris.substr(0, polaris.find("\nthrusters:") + 1);
  const int thrusters = static_cast<int>(std::count(vehicle.begin(), vehicle.end(), '\n')) + 1;
  std::ofstream(dir + "limits.yaml", std::ios::binary)
      << vehicle << "thrusters:\n  max_backward: -3\n  time_constant: 0.1\n  layout:\n"
      << "    - {name: a, position: [0, 0, 0], direction: [1, 0, 0], max_forward: 2}\n"
      << "    - {name: b, position: [0, 0, 0], direction: [0, 1, 0]}\n";
  EXPECT_TRUE(contains(parse_error("vehicle: " + dir + "limits.yaml\n"),
                       "limits.yaml:" + std::to_string(thrusters) +
                           ":1: thrusters: a vehicle file gives every key; missing: "
                           "thrusters.max_forward; allowed: "));
  std::ofstream(dir + "both.yaml", std::ios::binary)
      << vehicle << "thrusters:\n  angle_deg: 30\n  max_forward: 2\n  max_backward: -3\n"
      << "  time_constant: 0.1\n  layout:\n"
      << "    - {name: a, position: [0, 0, 0], direction: [1, 0, 0], max_forward: 2}\n";
  EXPECT_TRUE(contains(parse_error("vehicle: " + dir + "both.yaml\n"),
                       "both.yaml:" + std::to_string(thrusters + 1) +
                           ":3: thrusters.angle_deg: describes the paper's five thrusters"));
  std::ofstream(dir + "syntax.yaml", std::ios::binary) << "vehicle: {mass: 5\n";
  EXPECT_TRUE(contains(parse_error("nominal_vehicle: " + dir + "syntax.yaml\n"),
                       dir + "syntax.yaml:2:1: invalid YAML at line 2, column 1"));
  EXPECT_TRUE(contains(parse_error("vehicle: /dev/null/\n"), "vehicle: cannot read vehicle file"));
  EXPECT_EQ(parse_error("vehicle: /dev/zero\n"),
            "x.yaml:1:10: vehicle: '/dev/zero' is not a regular file; allowed: the path of a "
            "vehicle file");
  std::ofstream(dir + "extra.yaml", std::ios::binary) << text << "nominal_scale: 1\n";
  EXPECT_TRUE(
      contains(parse_error("vehicle: " + dir + "extra.yaml\n"),
               "extra.yaml:" + std::to_string(std::count(text.begin(), text.end(), '\n') + 1) +
                   ":1: nominal_scale: unknown key; allowed: vehicle, thrusters"));
}

}  // namespace
}  // namespace rovsmc
