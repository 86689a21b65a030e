// Robustness studies, library side: the counter-based generator, study files, draws, runs.csv
// and the summary.
#include "rovsmc/study.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "rovsmc/closed_loop.hpp"
#include "rovsmc/output_file.hpp"
#include "rovsmc/scenario.hpp"

namespace {

using rovsmc::Distribution;
using rovsmc::Study;
using rovsmc::StudyError;

// A short study: 1-s runs, settled after 0.5 s.
const std::string kShort = "set: [simulation.duration=1, simulation.settling_time=0.5]\n";

Study parse(const std::string& text) {
  return rovsmc::parse_study(text, "study.yaml", ".");
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const StudyError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(StudyGenerator, UniformIsInTheOpenUnitIntervalWithMeanOneHalf) {
  double sum = 0.0, sum_sq = 0.0;
  constexpr int kDraws = 200000;
  for (int i = 0; i < kDraws; ++i) {
    const double u = rovsmc::counter_uniform(1, static_cast<std::uint64_t>(i), 3, 0);
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
  }
  const double mean = sum / kDraws;
  const double variance = sum_sq / kDraws - mean * mean;
  // Standard error of the mean: sqrt(1/12 / N) = 6.5e-4; 5 sigma.
  EXPECT_NEAR(mean, 0.5, 3.3e-3);
  EXPECT_NEAR(variance, 1.0 / 12.0, 1e-3);
}

TEST(StudyGenerator, DependsOnlyOnTheCounter) {
  EXPECT_EQ(rovsmc::counter_hash(1, 2, 3, 4), rovsmc::counter_hash(1, 2, 3, 4));
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed : {1u, 2u}) {
    for (std::uint64_t i = 0; i < 3; ++i) {
      for (std::uint64_t k = 0; k < 3; ++k) seen.insert(rovsmc::counter_hash(seed, i, k, 0));
    }
  }
  EXPECT_EQ(seen.size(), 18u);
}

TEST(StudyGenerator, NormalHasItsMeanAndStdAndRespectsBounds) {
  Distribution d;
  d.kind = Distribution::Kind::kNormal;
  d.mean = 2.0;
  d.std = 0.5;
  double sum = 0.0, sum_sq = 0.0;
  constexpr int kDraws = 100000;
  for (int i = 0; i < kDraws; ++i) {
    const double x = rovsmc::draw(d, 9, static_cast<std::uint64_t>(i), 0, 0);
    sum += x;
    sum_sq += x * x;
  }
  const double mean = sum / kDraws;
  EXPECT_NEAR(mean, 2.0, 5 * 0.5 / std::sqrt(kDraws));
  EXPECT_NEAR(std::sqrt(sum_sq / kDraws - mean * mean), 0.5, 0.01);

  d.min = 1.9;
  d.max = 2.6;
  double lowest = 1e9, highest = -1e9;
  for (int i = 0; i < 20000; ++i) {
    const double x = rovsmc::draw(d, 9, static_cast<std::uint64_t>(i), 0, 1);
    lowest = std::min(lowest, x);
    highest = std::max(highest, x);
  }
  EXPECT_GE(lowest, 1.9);
  EXPECT_LE(highest, 2.6);
  EXPECT_LT(lowest, 1.91);
  EXPECT_GT(highest, 2.58);
}

TEST(StudyGenerator, UniformAndChoiceCoverTheirRange) {
  Distribution u;
  u.lo = -3.0;
  u.hi = 5.0;
  Distribution c;
  c.kind = Distribution::Kind::kChoice;
  c.choices = {"a", "b", "c"};
  std::vector<int> counts(3, 0);
  double sum = 0.0;
  constexpr int kDraws = 60000;
  for (int i = 0; i < kDraws; ++i) {
    const double x = rovsmc::draw(u, 4, static_cast<std::uint64_t>(i), 1, 0);
    ASSERT_GE(x, -3.0);
    ASSERT_LE(x, 5.0);
    sum += x;
    ++counts[static_cast<std::size_t>(rovsmc::draw(c, 4, static_cast<std::uint64_t>(i), 2, 0))];
  }
  EXPECT_NEAR(sum / kDraws, 1.0, 5 * 8.0 / std::sqrt(12.0 * kDraws));
  for (const int n : counts) EXPECT_NEAR(n, kDraws / 3, 600);
}

TEST(StudyFile, DrawsAreOverridesOfTheBaseScenario) {
  const Study s = parse(kShort +
                        "samples: 5\nseed: 3\nvary:\n"
                        "  vehicle.mass: {scale_uniform: [0.7, 1.3]}\n"
                        "  disturbance.amplitude: {uniform: [0, 0.3], per_dof: true}\n"
                        "  thrusters.saturate: {choice: [true, false]}\n");
  EXPECT_EQ(s.total_samples(), 5);
  EXPECT_EQ(s.controllers, (std::vector<std::string>{"antsmc", "ntsmc", "smc"}));
  EXPECT_EQ(s.value_columns(),
            (std::vector<std::string>{"vehicle.mass_scale", "disturbance.amplitude_x",
                                      "disturbance.amplitude_y", "disturbance.amplitude_z",
                                      "disturbance.amplitude_psi", "thrusters.saturate"}));
  const rovsmc::Sample a = rovsmc::draw_sample(s, 2);
  const rovsmc::Sample b = rovsmc::draw_sample(s, 2);
  EXPECT_EQ(a.values, b.values);
  ASSERT_EQ(a.overrides.size(), 3u);
  // A draw is its double, and the shortest text that reads back as it; a choice's name, text.
  ASSERT_TRUE(a.values[0].number.has_value());
  const double factor = *a.values[0].number;
  EXPECT_EQ(a.values[0].text, rovsmc::format_double(factor));
  EXPECT_FALSE(a.values[5].number.has_value());
  EXPECT_TRUE(a.values[5].text == "true" || a.values[5].text == "false") << a.values[5].text;
  EXPECT_GE(factor, 0.7);
  EXPECT_LE(factor, 1.3);
  const rovsmc::Scenario scenario = rovsmc::sample_scenario(s, a);
  EXPECT_EQ(scenario.loop.plant.mass, 5.1 * factor);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(scenario.loop.disturbance.amplitude[j], a.values[1 + j].number.value());
  }
  EXPECT_EQ(scenario.simulation.duration, 1.0);
  // Another sample draws other values.
  EXPECT_NE(rovsmc::draw_sample(s, 3).values, a.values);
}

TEST(StudyFile, TheExampleStudyLoadsWithItsBaseRelativeToItself) {
  const Study s = rovsmc::load_study(ROVSMC_SOURCE_DIR "/studies/model_error.yaml");
  EXPECT_EQ(s.total_samples(), 1000);
  EXPECT_EQ(s.vary.size(), 15u);
  EXPECT_NE(s.base_file.find("scenarios/paper.yaml"), std::string::npos);
}

// The example study's model error is per parameter: its plant draws move the plant, never the
// observer/controller model, which stays Section IV's 0.8 x Table I (as decimals).
TEST(StudyFile, TheExampleStudyDrawsThePlantAndKeepsTheNominalModelFixed) {
  const Study s = rovsmc::load_study(ROVSMC_SOURCE_DIR "/studies/model_error.yaml");
  const rovsmc::VehicleParameters table_one;
  const rovsmc::VehicleParameters expected = rovsmc::scaled(table_one, 0.8);
  for (const std::int64_t i : {0, 1, 7, 999}) {
    SCOPED_TRACE("sample " + std::to_string(i));
    const rovsmc::Scenario scenario = rovsmc::sample_scenario(s, rovsmc::draw_sample(s, i));
    ASSERT_TRUE(scenario.loop.nominal_vehicle.has_value());
    const rovsmc::ClosedLoop loop(scenario.loop);
    const rovsmc::VehicleParameters& nominal = loop.nominal_model().parameters();
    const rovsmc::VehicleParameters& plant = scenario.loop.plant;
    // The same model in every sample: 0.8 x Table I up to the decimals' last bit.
    EXPECT_NEAR(nominal.mass, expected.mass, 1e-14);
    EXPECT_EQ(nominal.weight, expected.weight);
    EXPECT_NEAR(nominal.buoyancy, expected.buoyancy, 1e-14);
    EXPECT_NEAR(nominal.inertia_z, expected.inertia_z, 1e-14);
    EXPECT_TRUE(nominal.added_mass.vec().isApprox(expected.added_mass.vec(), 1e-14));
    EXPECT_TRUE(nominal.linear_damping.vec().isApprox(expected.linear_damping.vec(), 1e-14));
    EXPECT_TRUE(nominal.quadratic_damping.vec().isApprox(expected.quadratic_damping.vec(), 1e-14));
    // The plant drawn within +-30 % of Table I, each parameter on its own.
    EXPECT_NE(plant.mass, table_one.mass);
    EXPECT_GE(plant.mass / table_one.mass, 0.7);
    EXPECT_LE(plant.mass / table_one.mass, 1.3);
    EXPECT_NE(plant.mass / table_one.mass, plant.inertia_z / table_one.inertia_z);
    EXPECT_NE(plant.added_mass.surge / table_one.added_mass.surge,
              plant.added_mass.sway / table_one.added_mass.sway);
    EXPECT_EQ(plant.weight, table_one.weight);
    EXPECT_EQ(plant.buoyancy, table_one.buoyancy);
  }
  // And the model is bitwise the same across samples.
  const auto nominal_of = [&](std::int64_t i) {
    return *rovsmc::sample_scenario(s, rovsmc::draw_sample(s, i)).loop.nominal_vehicle;
  };
  const rovsmc::VehicleParameters a = nominal_of(3);
  const rovsmc::VehicleParameters b = nominal_of(500);
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.inertia_z, b.inertia_z);
  EXPECT_EQ(a.added_mass.vec(), b.added_mass.vec());
  EXPECT_EQ(a.linear_damping.vec(), b.linear_damping.vec());
  EXPECT_EQ(a.quadratic_damping.vec(), b.quadratic_damping.vec());
}

// Without nominal_vehicle, the nominal model is nominal_scale x the drawn plant: it moves with
// every draw (the common-scale model error).
TEST(StudyFile, WithoutNominalVehicleTheModelFollowsThePlant) {
  const Study s =
      parse(kShort + "samples: 3\nvary:\n  vehicle.mass: {scale_uniform: [0.7, 1.3]}\n");
  for (const std::int64_t i : {0, 1, 2}) {
    const rovsmc::Scenario scenario = rovsmc::sample_scenario(s, rovsmc::draw_sample(s, i));
    EXPECT_FALSE(scenario.loop.nominal_vehicle.has_value());
    EXPECT_EQ(rovsmc::ClosedLoop(scenario.loop).nominal_model().parameters().mass,
              scenario.loop.plant.mass * 0.8);
  }
}

TEST(StudyFile, NominalVehicleKeysCanBeDrawnWhenTheBaseHasTheBlock) {
  const std::string set =
      "set: [simulation.duration=1, simulation.settling_time=0.5, nominal_vehicle.mass=4]\n";
  const Study s =
      parse(set + "samples: 2\nvary:\n  nominal_vehicle.mass: {scale_uniform: [0.9, 1.1]}\n");
  const rovsmc::Sample sample = rovsmc::draw_sample(s, 1);
  const rovsmc::Scenario scenario = rovsmc::sample_scenario(s, sample);
  EXPECT_EQ(scenario.loop.nominal_vehicle->mass, 4 * sample.values[0].number.value());
  EXPECT_EQ(scenario.loop.plant.mass, 5.1);
  // Drawing nominal_scale as well is the scenario's conflict: such a sample fails, named.
  const Study both = parse(set + "samples: 2\nvary:\n  nominal_scale: {uniform: [0.7, 1.3]}\n");
  try {
    (void)rovsmc::sample_scenario(both, rovsmc::draw_sample(both, 0));
    ADD_FAILURE() << "no ScenarioError";
  } catch (const rovsmc::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("conflicts with nominal_vehicle"), std::string::npos)
        << e.what();
  }
}

// A layout's thruster is named as --set names it: thrusters.layout.NAME.KEY.
TEST(StudyFile, ALayoutsThrusterKeysAreDrawnAndSweptByName) {
  const std::string set =
      "set: [simulation.duration=1, simulation.settling_time=0.5, vehicle=bluerov2_heavy]\n";
  const Study s =
      parse(set +
            "samples: 2\nvary:\n"
            "  thrusters.layout.front_left_horizontal.max_forward: {scale_uniform: [0.8, 1.2]}\n"
            "sweep:\n"
            "  thrusters.layout.rear_left_horizontal.time_constant: {values: [0.1, 0.3]}\n");
  EXPECT_EQ(s.total_samples(), 4);
  EXPECT_EQ(s.value_columns(),
            (std::vector<std::string>{"thrusters.layout.rear_left_horizontal.time_constant",
                                      "thrusters.layout.front_left_horizontal.max_forward_scale"}));
  const double base = s.base.loop.thrusters.layout[1].max_forward;
  const rovsmc::Sample sample = rovsmc::draw_sample(s, 3);
  const rovsmc::Scenario scenario = rovsmc::sample_scenario(s, sample);
  EXPECT_EQ(scenario.loop.thrusters.layout[3].time_constant, 0.3);
  EXPECT_EQ(scenario.loop.thrusters.layout[1].max_forward, base * sample.values[1].number.value());
  EXPECT_EQ(scenario.loop.thrusters.layout[0].max_forward, base);
  EXPECT_NE(
      error_of(set +
               "vary:\n  thrusters.layout.front_left_horizonal.max_forward: {uniform: [1, 2]}\n")
          .find("no scenario key 'thrusters.layout.front_left_horizonal'; did you mean "
                "'front_left_horizontal'?"),
      std::string::npos);
  // The vehicle itself can be swept.
  const Study vehicles = parse(kShort + "sweep:\n  vehicle: {values: [polaris, bluerov2_heavy]}\n");
  EXPECT_EQ(vehicles.total_samples(), 2);
  EXPECT_TRUE(rovsmc::sample_scenario(vehicles, rovsmc::draw_sample(vehicles, 0))
                  .loop.thrusters.layout.empty());
  EXPECT_EQ(rovsmc::sample_scenario(vehicles, rovsmc::draw_sample(vehicles, 1))
                .loop.thrusters.layout.size(),
            8u);
  // The paper's shortcut keys do not exist next to a layout.
  EXPECT_NE(error_of(set + "vary:\n  thrusters.angle_deg: {uniform: [20, 40]}\n")
                .find("no scenario key 'thrusters.angle_deg'"),
            std::string::npos);
}

TEST(StudyFile, SweepIsAGridTimesSamples) {
  const Study s = parse(kShort +
                        "samples: 2\nsweep:\n"
                        "  nominal_scale: {linspace: [0.6, 1.0, 3]}\n"
                        "  disturbance.frequency_hz: {values: [0.1, 0.2]}\n");
  EXPECT_EQ(s.grid_size(), 6);
  EXPECT_EQ(s.total_samples(), 12);
  EXPECT_EQ(s.sweep[0].values, (std::vector<std::string>{"0.6", "0.8", "1"}));
  // Row-major, the last key fastest; `samples` consecutive samples per grid point.
  // A numeric sweep value: its text as written and the double the sample runs with.
  using rovsmc::StudyValue;
  using Values = std::vector<StudyValue>;
  EXPECT_EQ(rovsmc::draw_sample(s, 0).values, (Values{{0.6, "0.6"}, {0.1, "0.1"}}));
  EXPECT_EQ(rovsmc::draw_sample(s, 1).values, (Values{{0.6, "0.6"}, {0.1, "0.1"}}));
  EXPECT_EQ(rovsmc::draw_sample(s, 2).values, (Values{{0.6, "0.6"}, {0.2, "0.2"}}));
  EXPECT_EQ(rovsmc::draw_sample(s, 11).values, (Values{{1.0, "1"}, {0.2, "0.2"}}));
  // A sweep over names: text only.
  const Study vehicles = parse(kShort + "sweep:\n  vehicle: {values: [polaris, bluerov2_heavy]}\n");
  EXPECT_EQ(rovsmc::draw_sample(vehicles, 1).values, (Values{{std::nullopt, "bluerov2_heavy"}}));
}

TEST(StudyFile, TheKernelsIntegratorCanBeSwept) {
  // docs/kernel.md's comparison of the two sub-step methods on a user's own scenario.
  const Study s = parse(
      "set: [controllers.antsmc.rate_hz=100]\ncontrollers: [antsmc]\nsamples: 1\nsweep:\n"
      "  controllers.antsmc.integrator: {values: [rk4, euler]}\n"
      "  controllers.antsmc.substeps: {values: [25, 50]}\n");
  EXPECT_EQ(s.total_samples(), 4);
  const rovsmc::Scenario last = rovsmc::sample_scenario(s, rovsmc::draw_sample(s, 3));
  EXPECT_EQ(last.find("antsmc")->sampling.integrator, rovsmc::Integrator::euler);
  EXPECT_EQ(last.find("antsmc")->sampling.substeps, 50);
  const rovsmc::Scenario first = rovsmc::sample_scenario(s, rovsmc::draw_sample(s, 0));
  EXPECT_EQ(first.find("antsmc")->sampling.integrator, rovsmc::Integrator::rk4);
}

TEST(StudyFile, BadFilesAreRejectedWithLocationKeyAndAllowedRange) {
  EXPECT_EQ(error_of("sampels: 3\n"),
            "study.yaml:1:1: sampels: unknown key; did you mean 'samples'?");
  EXPECT_EQ(
      error_of("vary:\n  vehicle.mas: {uniform: [1, 2]}\n"),
      "study.yaml:2:3: vary.vehicle.mas: no scenario key 'vehicle.mas'; did you mean 'mass'?");
  EXPECT_EQ(error_of("vary:\n  vehicle.mass: {uniform: [2, 1]}\n"),
            "study.yaml:2:27: vary.vehicle.mass.uniform: lo = 2 > hi = 1; allowed: lo <= hi");
  EXPECT_EQ(error_of("samples: 0\n"),
            "study.yaml:1:10: samples: 0 is out of range; allowed: an integer 1..10000000");
  EXPECT_NE(error_of("controllers: [antsmc, foo]\n").find("'foo' is not a controller"),
            std::string::npos);
  EXPECT_NE(error_of("vary:\n  vehicle.mass: {normal: {mean: 1, std: 0}}\n")
                .find("vary.vehicle.mass.normal.std: 0 is out of range; allowed: std > 0"),
            std::string::npos);
  EXPECT_NE(error_of("vary:\n  vehicle.mass: {normal: {mean: 1, std: 0.1, min: 3, max: 4}}\n")
                .find("too little of the normal's probability"),
            std::string::npos);
  EXPECT_NE(error_of("vary:\n  vehicle.mass: {uniform: [1, 2], per_dof: true}\n")
                .find("vary.vehicle.mass: the value [5.1,5.1,5.1,5.1] does not apply"),
            std::string::npos);
  EXPECT_NE(
      error_of("vary:\n  vehicle.mass: {uniform: [1, 2]\n").find("study.yaml:3:1: YAML syntax"),
      std::string::npos);
  EXPECT_NE(error_of("sweep:\n  vehicle.mass: {values: [-1]}\n").find("sweep.vehicle.mass"),
            std::string::npos);
  EXPECT_NE(error_of("spec: {tracking_rms: 1}\n").find("did you mean 'tracking_rms_max'"),
            std::string::npos);
}

std::vector<rovsmc::StudyRun> run_all(const Study& s) {
  std::vector<rovsmc::StudyRun> runs;
  for (std::int64_t i = 0; i < s.total_samples(); ++i) {
    for (rovsmc::StudyRun& run : rovsmc::run_sample(s, i)) runs.push_back(std::move(run));
  }
  return runs;
}

TEST(StudyRuns, InvalidAndDivergingSamplesAreRecordedNotThrown) {
  // divergence_limit 0.3 stops the run at the first step (the observer filter starts at -0.31);
  // a settling time beyond the duration is an invalid scenario.
  const Study s = parse(kShort +
                        "controllers: [smc]\nsamples: 12\nvary:\n"
                        "  simulation.divergence_limit: {choice: [1000000, 0.3]}\n"
                        "  simulation.settling_time: {uniform: [0.2, 1.5]}\n");
  std::set<std::string> statuses;
  const std::vector<rovsmc::StudyRun> runs = run_all(s);
  for (const rovsmc::StudyRun& run : runs) {
    statuses.insert(rovsmc::status_name(run.status));
    if (run.status != rovsmc::StudyRun::Status::kOk) {
      EXPECT_FALSE(run.reason.empty());
    }
  }
  EXPECT_EQ(statuses, (std::set<std::string>{"ok", "diverged", "failed"}));
  ASSERT_EQ(runs.size(), 12u);
  const auto json = nlohmann::json::parse(rovsmc::summary_json(s, runs, false));
  EXPECT_EQ(json["partial"], false);
  EXPECT_EQ(json["runs_done"], 12);
}

TEST(StudyRuns, AStopRequestInterruptsTheRunInFlightAndTheRestOfTheSample) {
  const Study s = parse(kShort + "controllers: [antsmc, smc]\nsamples: 1\n");
  const auto runs = rovsmc::run_sample(s, 0, [] { return true; });
  ASSERT_EQ(runs.size(), 2u);
  for (const rovsmc::StudyRun& run : runs) {
    EXPECT_EQ(run.status, rovsmc::StudyRun::Status::kInterrupted);
  }
  // simulate() polls every kStopPollSteps = 1024 steps of 0.2 ms.
  EXPECT_EQ(runs[0].reason, "stopped at t = 0.2048 s");
  EXPECT_EQ(runs[1].reason, "not started");
  const auto json = nlohmann::json::parse(rovsmc::summary_json(s, runs, true));
  EXPECT_EQ(json["runs_done"], 0);
  EXPECT_EQ(json["controllers"]["antsmc"]["runs"], 0);
  const auto never = rovsmc::run_sample(s, 0, [] { return false; });
  EXPECT_EQ(never[0].status, rovsmc::StudyRun::Status::kOk);
}

TEST(StudyRuns, AStopRequestStopsTheRerunOfAWorstRunToo) {
  const Study s = parse(kShort + "controllers: [antsmc]\nsamples: 1\n");
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "rovsmc_rerun";
  std::filesystem::create_directories(dir);
  const std::string csv = (dir / "sample0_antsmc.csv").string();
  EXPECT_FALSE(rovsmc::rerun_with_log(s, 0, "antsmc", csv, [] { return true; }));
  EXPECT_FALSE(std::filesystem::exists(csv));
  EXPECT_TRUE(std::filesystem::exists(dir / "sample0_antsmc.partial.csv"));
  EXPECT_TRUE(rovsmc::rerun_with_log(s, 0, "antsmc", csv));
  EXPECT_TRUE(std::filesystem::exists(csv));
  EXPECT_FALSE(std::filesystem::exists(dir / "sample0_antsmc.partial.csv"));
}

// A small study with every status and a value column, for the runs.csv tests.
const std::string kCsvStudy = kShort +
                              "controllers: [antsmc, smc]\nsamples: 4\nvary:\n"
                              "  simulation.divergence_limit: {choice: [1000000, 0.3]}\n";

TEST(RunsCsv, ReadsBackIntoTheSameTypedRunsAndBytes) {
  const Study s = parse(kCsvStudy);
  const std::vector<rovsmc::StudyRun> runs = run_all(s);
  const std::string csv = rovsmc::runs_csv(s, runs);
  const std::vector<rovsmc::StudyRun> back = rovsmc::read_runs_csv(s, csv, "runs.csv");
  ASSERT_EQ(back.size(), runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(back[i].sample, runs[i].sample);
    EXPECT_EQ(back[i].controller, runs[i].controller);
    EXPECT_EQ(back[i].status, runs[i].status);
    EXPECT_EQ(back[i].values, runs[i].values);
    if (runs[i].status == rovsmc::StudyRun::Status::kOk) {
      EXPECT_EQ(back[i].metrics.control_energy, runs[i].metrics.control_energy);
      EXPECT_EQ(back[i].metrics.thrust_total_variation, runs[i].metrics.thrust_total_variation);
    }
  }
  EXPECT_EQ(rovsmc::runs_csv(s, back), csv);
  EXPECT_EQ(rovsmc::summary_json(s, back, false), rovsmc::summary_json(s, runs, false));
}

// `csv` with column `a` and column `b` swapped on every line.
std::string swap_columns(const std::string& csv, std::size_t a, std::size_t b) {
  std::string out;
  std::size_t start = 0;
  while (start < csv.size()) {
    const std::size_t end = csv.find('\n', start);
    std::vector<std::string> f;
    std::size_t p = start;
    while (true) {
      const std::size_t comma = csv.find(',', p);
      if (comma == std::string::npos || comma > end) {
        f.push_back(csv.substr(p, end - p));
        break;
      }
      f.push_back(csv.substr(p, comma - p));
      p = comma + 1;
    }
    std::swap(f[a], f[b]);
    for (std::size_t i = 0; i < f.size(); ++i) out += (i ? "," : "") + f[i];
    out += '\n';
    start = end + 1;
  }
  return out;
}

TEST(RunsCsv, ColumnsAreFoundByNameNotPosition) {
  const Study s = parse(kCsvStudy);
  const std::vector<rovsmc::StudyRun> runs = run_all(s);
  const std::string csv = rovsmc::runs_csv(s, runs);
  const auto columns = rovsmc::runs_csv_columns(s);
  const auto at = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) -
                                    columns.begin());
  };
  const std::string swapped = swap_columns(csv, at("control_energy"), at("tracking_rms_x"));
  ASSERT_NE(swapped, csv);
  EXPECT_EQ(rovsmc::runs_csv(s, rovsmc::read_runs_csv(s, swapped, "shard/runs.csv")), csv);
}

std::string read_error(const Study& s, const std::string& csv) {
  try {
    rovsmc::read_runs_csv(s, csv, "runs.csv");
  } catch (const StudyError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RunsCsv, BadFilesAreRefusedNamingLineAndColumn) {
  const Study s = parse(kCsvStudy);
  const std::string csv = rovsmc::runs_csv(s, run_all(s));
  const std::string header = rovsmc::runs_csv_header(s);
  // The first ok row of antsmc.
  const std::size_t ok = csv.rfind('\n', csv.find(",antsmc,ok,")) + 1;
  const std::string row = csv.substr(ok, csv.find('\n', ok) + 1 - ok);
  ASSERT_EQ(row.find(",antsmc,ok,"), row.find(',', row.find(',') + 1)) << row;
  const auto replaced = [&](const std::string& text, const std::string& from,
                            const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_EQ(read_error(s, ""), "runs.csv:1: no header line (an empty or truncated runs.csv)");
  EXPECT_NE(read_error(s, replaced(header, ",final_gamma2_psi", "") + row)
                .find("runs.csv:1: no column 'final_gamma2_psi'"),
            std::string::npos);
  EXPECT_NE(read_error(s, replaced(header, "tracking_rms_x", "tracking_rms_q") + row)
                .find("runs.csv:1: unknown column 'tracking_rms_q'"),
            std::string::npos);
  EXPECT_EQ(read_error(s, header + replaced(row, ",antsmc,", ",pid,")),
            "runs.csv:2: column 'controller' is 'pid'; not a controller of the study");
  EXPECT_EQ(read_error(s, header + replaced(row, ",ok,", ",fine,")),
            "runs.csv:2: column 'status' is 'fine'; allowed: ok, diverged, failed, interrupted");
  EXPECT_EQ(read_error(s, header + "9" + row.substr(row.find(','))),
            "runs.csv:2: column 'sample' is '9'; allowed: an integer 0..3");
  const std::size_t last_comma = row.rfind(',');
  EXPECT_EQ(read_error(s, header + row.substr(0, last_comma) + ",0.1x\n"),
            "runs.csv:2: column 'final_gamma2_psi' is '0.1x'; allowed: a number (or nan, inf, "
            "-inf)");
  EXPECT_EQ(read_error(s, header + row.substr(0, last_comma) + "\n"),
            "runs.csv:2: " + std::to_string(rovsmc::runs_csv_columns(s).size() - 1) +
                " fields; expected " + std::to_string(rovsmc::runs_csv_columns(s).size()));
  EXPECT_EQ(read_error(s, header + row.substr(0, row.size() - 1)),
            "runs.csv:2: truncated row (no newline)");
  EXPECT_EQ(read_error(s, header + replaced(row, ",ok,", ",failed,"))
                .rfind("runs.csv:2: column 'tracking_rms_x' is '", 0),
            0u);
}

// A sweep over vehicles of 5 and 8 thrusters: one header with u1..u8, found at load time, every
// row that many fields, POLARIS's u6..u8 empty; read back into the same runs and bytes.
const std::string kMixedStudy =
    "set: [simulation.duration=0.2, simulation.settling_time=0.1]\n"
    "controllers: [antsmc]\nsamples: 1\n"
    "sweep:\n  vehicle: {values: [polaris, bluerov2_heavy]}\n";

TEST(RunsCsv, AVehicleSweepHasTheLargestThrusterCountsColumns) {
  const Study s = parse(kMixedStudy);
  EXPECT_EQ(s.thruster_columns(), 8);
  ASSERT_EQ(s.layouts.size(), 3u);
  EXPECT_EQ(s.layouts[0].key, "");
  EXPECT_EQ(s.layouts[0].thrusters, (std::vector<std::string>{"u1", "u2", "u3", "u4", "u5"}));
  EXPECT_EQ(s.layouts[1].value, "polaris");
  EXPECT_EQ(s.layouts[1].thrusters, s.layouts[0].thrusters);
  EXPECT_EQ(s.layouts[2].key, "vehicle");
  EXPECT_EQ(s.layouts[2].value, "bluerov2_heavy");
  EXPECT_EQ(s.layouts[2].thrusters.size(), 8u);
  EXPECT_EQ(s.layouts[2].thrusters[1], "front_left_horizontal");
  const auto columns = rovsmc::runs_csv_columns(s);
  EXPECT_NE(std::find(columns.begin(), columns.end(), "thrust_total_variation_u8"), columns.end());
  EXPECT_EQ(std::find(columns.begin(), columns.end(), "thrust_total_variation_u9"), columns.end());

  const std::vector<rovsmc::StudyRun> runs = run_all(s);
  ASSERT_EQ(runs.size(), 2u);
  ASSERT_EQ(runs[0].status, rovsmc::StudyRun::Status::kOk) << runs[0].reason;
  ASSERT_EQ(runs[1].status, rovsmc::StudyRun::Status::kOk) << runs[1].reason;
  EXPECT_EQ(runs[0].metrics.thruster_count, 5);
  EXPECT_EQ(runs[1].metrics.thruster_count, 8);
  const std::string csv = rovsmc::runs_csv(s, runs);
  std::size_t start = 0;
  for (int line = 0; line < 3; ++line) {
    const std::size_t end = csv.find('\n', start);
    EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin() + static_cast<long>(start),
                                                  csv.begin() + static_cast<long>(end), ',')) +
                  1,
              columns.size())
        << "line " << line + 1;
    start = end + 1;
  }
  const std::vector<rovsmc::StudyRun> back = rovsmc::read_runs_csv(s, csv, "runs.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].metrics.thruster_count, 5);
  EXPECT_EQ(back[1].metrics.thruster_count, 8);
  EXPECT_EQ(back[1].metrics.thrust_total_variation, runs[1].metrics.thrust_total_variation);
  EXPECT_EQ(rovsmc::runs_csv(s, back), csv);
  // POLARIS's row: u1..u5 numbers, u6..u8 empty; a number past its fifth thruster is refused.
  const std::size_t polaris = csv.find('\n') + 1;
  const std::string row = csv.substr(polaris, csv.find('\n', polaris) + 1 - polaris);
  std::vector<std::string> fields;
  for (std::size_t p = 0, comma = 0; comma != std::string::npos; p = comma + 1) {
    comma = row.find(',', p);
    fields.push_back(row.substr(p, comma == std::string::npos ? row.size() - 1 - p : comma - p));
  }
  const auto at = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) -
                                    columns.begin());
  };
  EXPECT_NE(fields[at("thrust_total_variation_u5")], "");
  EXPECT_EQ(fields[at("thrust_total_variation_u6")], "");
  EXPECT_EQ(fields[at("command_total_variation_u8")], "");
  fields[at("thrust_total_variation_u7")] = "1";
  std::string filled;
  for (const std::string& f : fields) filled += (filled.empty() ? "" : ",") + f;
  filled += "\n";
  EXPECT_EQ(read_error(s, rovsmc::runs_csv_header(s) + filled),
            "runs.csv:2: column 'thrust_total_variation_u7' is '1'; allowed: empty, past the "
            "run's 5 thrusters (the numbers its first per-thruster metric gives)");
  // thrusters.json names both vehicles' thrusters.
  const auto json = nlohmann::json::parse(rovsmc::thrusters_json(s));
  EXPECT_EQ(json["thruster_columns"], 8);
  EXPECT_EQ(json["base"].size(), 5u);
  ASSERT_EQ(json["values"].size(), 2u);
  EXPECT_EQ(json["values"][1]["value"], "bluerov2_heavy");
  EXPECT_EQ(json["values"][1]["thrusters"].size(), 8u);
  // summary.json's metric schema names the columns u1..u8.
  const auto summary = nlohmann::json::parse(rovsmc::summary_json(s, runs, false));
  for (const auto& metric : summary["metric_schema"]) {
    if (metric["shape"] == "per_thruster") {
      EXPECT_EQ(metric["components"].size(), 8u);
    }
  }
}

// A choice of vehicle in `vary` is found at load time too; keys that do not change the layout
// add no entries, and the paper's own study keeps its five columns.
TEST(RunsCsv, AVehicleChoiceIsFoundAtLoadTimeAndOtherKeysAddNoLayouts) {
  const Study chosen = parse(kShort +
                             "vary:\n  vehicle: {choice: [bluerov2_heavy, polaris]}\n"
                             "  thrusters.saturate: {choice: [true, false]}\n");
  EXPECT_EQ(chosen.thruster_columns(), 8);
  ASSERT_EQ(chosen.layouts.size(), 3u);
  EXPECT_EQ(chosen.layouts[1].value, "bluerov2_heavy");
  const Study paper = parse(kCsvStudy);
  EXPECT_EQ(paper.thruster_columns(), 5);
  EXPECT_EQ(paper.layouts.size(), 1u);
  const Study heavy =
      parse("set: [simulation.duration=1, simulation.settling_time=0.5, vehicle=bluerov2_heavy]\n");
  EXPECT_EQ(heavy.thruster_columns(), 8);
  EXPECT_EQ(heavy.layouts.size(), 1u);
}

TEST(StudySummary, PercentilesInterpolateLinearly) {
  const std::vector<double> v{1.0, 2.0, 3.0, 4.0, 5.0};
  EXPECT_EQ(rovsmc::percentile(v, 50), 3.0);
  EXPECT_EQ(rovsmc::percentile(v, 0), 1.0);
  EXPECT_EQ(rovsmc::percentile(v, 100), 5.0);
  EXPECT_DOUBLE_EQ(rovsmc::percentile(v, 5), 1.2);
  EXPECT_DOUBLE_EQ(rovsmc::percentile(v, 95), 4.8);
  EXPECT_TRUE(std::isnan(rovsmc::percentile({}, 50)));
}

TEST(StudySummary, SuccessMeansOkAndEveryThresholdOnEveryDof) {
  const Study s =
      parse(kShort + "controllers: [antsmc]\nsamples: 1\nspec: {tracking_rms_max: 1}\n");
  const std::vector<rovsmc::StudyRun> runs = rovsmc::run_sample(s, 0);
  const auto loose = nlohmann::json::parse(rovsmc::summary_json(s, runs, false));
  EXPECT_EQ(loose["controllers"]["antsmc"]["successes"], 1);
  EXPECT_EQ(loose["controllers"]["antsmc"]["success_rate"], 1.0);
  const Study strict =
      parse(kShort + "controllers: [antsmc]\nsamples: 1\nspec: {tracking_rms_max: 1e-9}\n");
  const auto tight = nlohmann::json::parse(rovsmc::summary_json(strict, runs, false));
  EXPECT_EQ(tight["controllers"]["antsmc"]["successes"], 0);
  EXPECT_EQ(tight["controllers"]["antsmc"]["success_rate"], 0.0);
}

TEST(StudySummary, NamesTheMetricEachThresholdBounds) {
  const Study s = parse(kShort +
                        "controllers: [antsmc]\nsamples: 1\n"
                        "spec: {chattering_max: 1000, tracking_rms_max: 1}\n");
  const auto json = nlohmann::json::parse(rovsmc::summary_json(s, rovsmc::run_sample(s, 0), false));
  EXPECT_EQ(json["spec"]["chattering_max"], 1000.0);
  EXPECT_EQ(
      json["spec_metrics"],
      nlohmann::json::parse(
          R"({"tracking_rms_max": "tracking_rms", "chattering_max": "tau_total_variation"})"));
  // Every threshold bounds a metric of the metric list (the figures look its columns up).
  for (const rovsmc::SpecThreshold& t : rovsmc::kSpecThresholds) {
    EXPECT_NE(rovsmc::find_metric(t.metric), nullptr) << t.key;
  }
}

TEST(StudySummary, NamesTheMainMetricsFromTheMetricList) {
  const Study s = parse(kShort + "controllers: [antsmc]\nsamples: 1\n");
  const auto json = nlohmann::json::parse(rovsmc::summary_json(s, rovsmc::run_sample(s, 0), false));
  EXPECT_EQ(json["metrics"]["chattering"], "max over DOF of tau_total_variation [N/s, N m/s]");
  EXPECT_EQ(json["metrics"]["saturation_fraction"], "saturation_fraction");
  EXPECT_EQ(json["metrics"]["control_energy"], "control_energy [N^2 s]");
  // The metrics of every run (runs.csv's), not the allocation's (reported with wls only).
  const auto list = rovsmc::metric_list();
  ASSERT_EQ(json["metric_schema"].size(),
            static_cast<std::size_t>(std::count_if(
                list.begin(), list.end(), [](const auto& m) { return m.reported_in == nullptr; })));
  EXPECT_EQ(json["metric_schema"][4]["name"], "velocity_estimate_rms");
  EXPECT_EQ(json["metric_schema"][4]["components"], (nlohmann::json{"u", "v", "w", "r"}));
}

}  // namespace
