// The command-line contract: files, CSV shape, exit statuses and messages.
#include <gtest/gtest.h>

#include "cli_support.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using rovsmc::test::listing;
using rovsmc::test::read;
using rovsmc::test::Result;
using rovsmc::test::rovsmc;
using rovsmc::test::write_file;

fs::path fresh_dir(const std::string& name) {
  return rovsmc::test::fresh_dir("rovsmc_cli_", name);
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) out.push_back(line);
  return out;
}

constexpr const char* kHeader =
    "t,x,y,z,psi,u,v,w,r,x_hat,y_hat,z_hat,psi_hat,u_hat,v_hat,w_hat,r_hat,x_d,y_d,z_d,psi_d,"
    "tau_x,tau_y,tau_z,tau_psi,u1,u2,u3,u4,u5,s_x,s_y,s_z,s_psi,K_x,K_y,K_z,K_psi,gamma2_x,"
    "gamma2_y,gamma2_z,gamma2_psi";

const std::string kShort = "--set simulation.duration=1 --set simulation.settling_time=0.5";

TEST(Cli, RunWritesOneCsvPerControllerAndMetrics) {
  const fs::path dir = fresh_dir("run");
  const Result r = rovsmc("run " + kShort + " --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(listing(dir),
            (std::vector<std::string>{"antsmc.csv", "metrics.json", "ntsmc.csv", "smc.csv"}));
  const std::vector<std::string> rows = lines(read(dir / "antsmc.csv"));
  ASSERT_EQ(rows.size(), 1u + 1001u);  // header, t = 0, 0.001, ..., 1
  EXPECT_EQ(rows[0], kHeader);
  EXPECT_EQ(rows[1].substr(0, 2), "0,");
  EXPECT_EQ(rows[2].substr(0, 6), "0.001,");
  EXPECT_EQ(rows.back().substr(0, 2), "1,");
  EXPECT_EQ(std::count(rows[1].begin(), rows[1].end(), ','), 41);
  // Initial values of Section IV in the first row: eta = -0.2, nu = 0, eta_hat = 0, nu_hat = -0.2.
  EXPECT_EQ(rows[1].substr(0, 40), "0,-0.2,-0.2,-0.2,-0.2,0,0,0,0,0,0,0,0,-0");
  const std::string metrics = read(dir / "metrics.json");
  for (const char* key :
       {"\"antsmc\"", "\"ntsmc\"", "\"smc\"", "\"tracking_rms\"", "\"convergence_time\"",
        "\"observer_convergence_time\"", "\"velocity_estimate_rms\"", "\"tau_total_variation\"",
        "\"thrust_total_variation\"", "\"control_energy\"", "\"saturation_fraction\"",
        "\"final_gain\"", "\"final_gamma2\""}) {
    EXPECT_NE(metrics.find(key), std::string::npos) << key;
  }
}

TEST(Cli, SelectedControllerOnly) {
  const fs::path dir = fresh_dir("select");
  const Result r = rovsmc("run " + kShort + " --controller ntsmc --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"metrics.json", "ntsmc.csv"}));
}

TEST(Cli, RunsAreByteIdenticalAndScenarioRoundTrips) {
  const fs::path a = fresh_dir("det_a");
  const fs::path b = fresh_dir("det_b");
  const fs::path c = fresh_dir("det_c");
  ASSERT_EQ(rovsmc("run " + kShort + " -q --out " + a.string()).status, 0);
  ASSERT_EQ(rovsmc("run " + kShort + " -q --out " + b.string()).status, 0);
  // The resolved scenario, printed and read back, gives the same bytes again.
  const Result printed = rovsmc("scenario " + kShort);
  ASSERT_EQ(printed.status, 0) << printed.output;
  const fs::path file = write_file(c, "resolved.yaml", printed.output);
  ASSERT_EQ(rovsmc("run -q --scenario " + file.string() + " --out " + c.string()).status, 0);
  for (const char* name : {"antsmc.csv", "ntsmc.csv", "smc.csv"}) {
    EXPECT_EQ(read(a / name), read(b / name)) << name;
    EXPECT_EQ(read(a / name), read(c / name)) << name;
  }
  EXPECT_EQ(read(a / "metrics.json"), read(b / "metrics.json"));
}

TEST(Cli, ShippedPaperScenarioEqualsBuiltIn) {
  const Result builtin = rovsmc("scenario");
  const Result shipped =
      rovsmc(std::string("scenario --scenario ") + ROVSMC_SOURCE_DIR + "/scenarios/paper.yaml");
  ASSERT_EQ(builtin.status, 0);
  ASSERT_EQ(shipped.status, 0) << shipped.output;
  EXPECT_EQ(builtin.output, shipped.output);
}

// `rovsmc scenario --keys` prints docs/scenario-keys.md, byte for byte.
TEST(Cli, ScenarioKeysPrintsTheKeyTableOfTheDocs) {
  const Result r = rovsmc("scenario --keys");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(std::string(ROVSMC_SOURCE_DIR) + "/docs/scenario-keys.md", std::ios::binary);
  std::stringstream doc;
  doc << in.rdbuf();
  EXPECT_EQ(r.output, doc.str());
}

TEST(Cli, CheckAcceptsAGoodFile) {
  const Result r = rovsmc(std::string("check ") + ROVSMC_SOURCE_DIR + "/scenarios/paper.yaml");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("ok"), std::string::npos);
}

TEST(Cli, SensorBlockIsCheckedAndRoundTrips) {
  const std::string set =
      " --set sensor.noise_std=[0.02,0.02,0.005,0.005] --set sensor.rate_hz=10"
      " --set sensor.latency=0.2 --set sensor.quantization=1/1024 --set sensor.seed=42";
  const Result check =
      rovsmc("check " + std::string(ROVSMC_SOURCE_DIR) + "/scenarios/paper.yaml" + set);
  EXPECT_EQ(check.status, 0) << check.output;
  const Result printed = rovsmc("scenario" + set);
  ASSERT_EQ(printed.status, 0) << printed.output;
  EXPECT_NE(printed.output.find("sensor:\n  noise_std: [0.02, 0.02, 0.005, 0.005]\n  bias: 0\n"
                                "  quantization: 0.0009765625\n  rate_hz: 10\n  latency: 0.2\n"
                                "  seed: 42\n"),
            std::string::npos)
      << printed.output;
  const fs::path file = write_file(fresh_dir("sensor"), "resolved.yaml", printed.output);
  const Result again = rovsmc("scenario --scenario " + file.string());
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(again.output, printed.output);
}

struct BadInput {
  std::string name;
  std::string yaml;                   // scenario file contents ("" = no file)
  std::string arguments;              // after "check FILE" or "run"
  std::vector<std::string> expected;  // substrings of the message
};

// Test names and failure messages show the case's name, not the struct's bytes.
void PrintTo(const BadInput& c, std::ostream* os) {
  *os << c.name;
}

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ExitsTwoNamingTheProblem) {
  const BadInput& c = GetParam();
  const fs::path dir = fresh_dir("bad_" + c.name);
  std::string arguments;
  if (!c.yaml.empty()) {
    const fs::path file = write_file(dir, "s.yaml", c.yaml);
    arguments = "check " + file.string() + " " + c.arguments;
  } else {
    arguments = c.arguments + " --out " + (dir / "out").string();
  }
  const Result r = rovsmc(arguments);
  EXPECT_EQ(r.status, 2) << r.output;
  for (const std::string& s : c.expected) {
    EXPECT_NE(r.output.find(s), std::string::npos) << "missing '" << s << "' in: " << r.output;
  }
  // Nothing written for bad input.
  EXPECT_FALSE(fs::exists(dir / "out" / "metrics.json"));
}

INSTANTIATE_TEST_SUITE_P(
    Messages, CliBadInput,
    ::testing::Values(
        BadInput{"syntax", "simulation: {duration: 5\n", "", {"s.yaml:", "line"}},
        BadInput{"unknown_key", "vehicle:\n  mas: 5\n", "", {"s.yaml:2:", "vehicle.mas", "mass"}},
        BadInput{"wrong_type",
                 "simulation:\n  duration: abc\n",
                 "",
                 {"s.yaml:2:", "simulation.duration"}},
        BadInput{"alpha",
                 "controllers:\n  ntsmc:\n    law: {alpha: 2.5}\n",
                 "",
                 {"s.yaml:3:", "controllers.ntsmc.law.alpha", "(1, 2)"}},
        BadInput{"step_gt_duration",
                 "simulation: {duration: 1, step: 2}\n",
                 "",
                 {"s.yaml:1:", "simulation.step"}},
        BadInput{"negative_gain",
                 "controllers:\n  smc:\n    observer: {gamma1: -8}\n",
                 "",
                 {"s.yaml:3:", "controllers.smc.observer.gamma1"}},
        BadInput{"zero_time_constant",
                 "thrusters:\n  time_constant: 0\n",
                 "",
                 {"s.yaml:2:", "thrusters.time_constant"}},
        BadInput{"non_finite",
                 "reference:\n  amplitude: .nan\n",
                 "",
                 {"s.yaml:2:", "reference.amplitude"}},
        BadInput{
            "wrong_length", "initial:\n  eta: [1, 2, 3]\n", "", {"s.yaml:2:", "initial.eta", "4"}},
        BadInput{"no_thrusters",
                 "thrusters:\n  layout: []\n",
                 "",
                 {"s.yaml:2:11: thrusters.layout: no thrusters; allowed: 1 to 12 thrusters"}},
        BadInput{"zero_direction",
                 "thrusters:\n  layout:\n"
                 "    - {name: a, position: [0, 0, 0], direction: [0, 0, 0]}\n",
                 "",
                 {"s.yaml:3:49: thrusters.layout[0].direction: the zero vector has no direction"}},
        BadInput{"rank_deficient",
                 "thrusters:\n  layout:\n"
                 "    - {name: a, position: [0, 0, 0], direction: [1, 0, 0]}\n"
                 "    - {name: b, position: [0, 0, 0], direction: [0, 1, 0]}\n"
                 "    - {name: c, position: [1, 0, 0], direction: [0, 1, 0]}\n",
                 "",
                 {"s.yaml:3:5: thrusters.layout: B does not have rank 4: heave (Z) cannot be "
                  "actuated"}},
        BadInput{"shortcut_with_layout",
                 "thrusters:\n  lever_arm: 0.2\n  layout:\n"
                 "    - {name: a, position: [0, 0, 0], direction: [1, 0, 0]}\n",
                 "",
                 {"s.yaml:2:3: thrusters.lever_arm: describes the paper's five thrusters"}},
        BadInput{"unknown_vehicle",
                 "",
                 "run --set vehicle=bluerov2",
                 {"--set vehicle=bluerov2: vehicle: unknown vehicle 'bluerov2' (did you mean "
                  "'bluerov2_heavy'?)"}},
        BadInput{"override_range",
                 "",
                 "run --set simulation.step=-1",
                 {"--set simulation.step=-1", "simulation.step"}},
        BadInput{"override_unknown",
                 "",
                 "run --set simulation.durations=5",
                 {"simulation.durations", "duration"}},
        BadInput{"missing_file", "", "run --scenario /nonexistent/x.yaml", {"/nonexistent/x.yaml"}},
        BadInput{"unknown_controller", "", "run --controller antsmx", {"antsmx", "antsmc"}},
        BadInput{"usage", "", "run --no-such-option", {"--no-such-option"}},
        BadInput{"sensor_rate",
                 "sensor:\n  rate_hz: 300\n",
                 "",
                 {"s.yaml:2:", "sensor.rate_hz", "simulation.step", "312.5"}},
        // nominal_scale x plant overflowing used to abort (exit 134) in a sampled run's kernel.
        BadInput{"nominal_scale_overflow",
                 "",
                 "run --set nominal_scale=1e308 --set controllers.antsmc.rate_hz=100",
                 {"--set nominal_scale=1e308", "nominal_scale", "infinite"}},
        BadInput{"no_subcommand", "", "", {"subcommand"}},
        BadInput{"unknown_command",
                 "",
                 "fly",
                 {"'fly' is not a rovsmc command",
                  "commands: run, paper, plot, compare, scenario, check"}},
        BadInput{"mistyped_command", "", "rnu", {"'rnu' is not", "did you mean 'run'?"}},
        BadInput{"mistyped_command_study", "", "stduy", {"did you mean 'study'?"}}),
    [](const auto& test_info) { return test_info.param.name; });

TEST(Cli, NumericalFailureExitsThreeWithPartialCsv) {
  // A divergence limit below the initial |eta| = 0.2 trips the runaway guard on the first step.
  const fs::path dir = fresh_dir("numerical");
  const Result r =
      rovsmc("run " + kShort + " --controller smc --set simulation.divergence_limit=0.1 --out " +
             dir.string());
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("t = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("eta.x"), std::string::npos) << r.output;
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"metrics.json", "smc.partial.csv"}));
  EXPECT_NE(read(dir / "metrics.json").find("\"diverged\""), std::string::npos);
  EXPECT_EQ(lines(read(dir / "smc.partial.csv"))[0], kHeader);
}

// An empty scenario file is almost always a mistake (a truncated copy, a wrong path): it is
// refused, not taken for "all defaults", and the message says how to run the paper's.
TEST(Cli, EmptyScenarioFileIsRefused) {
  const fs::path dir = fresh_dir("empty_scenario");
  for (const std::string& text : {std::string(), std::string("  \n\n\t\n")}) {
    const fs::path file = write_file(dir, "empty.yaml", text);
    for (const std::string command : {"run", "check", "scenario"}) {
      const std::string arguments = std::string(command) == "check"
                                        ? "check " + file.string()
                                        : command + " --scenario " + file.string();
      const Result r =
          rovsmc(arguments + (std::string(command) == "run" ? " --out " + (dir / "out").string()
                                                            : std::string()));
      EXPECT_EQ(r.status, 2) << arguments << ": " << r.output;
      EXPECT_NE(r.output.find(file.string() + ": the scenario file is empty"), std::string::npos)
          << r.output;
      EXPECT_NE(r.output.find("omit --scenario"), std::string::npos) << r.output;
    }
    EXPECT_FALSE(fs::exists(dir / "out" / "metrics.json"));
  }
}

// A mistyped option gets the CLI's own error and the closest option of that command, on every
// command, not CLI11's "The following arguments were not expected".
TEST(Cli, MistypedOptionGetsADidYouMeanOnEveryCommand) {
  struct Case {
    std::string arguments, option, command, closest;
  };
  for (const Case& c : {
           Case{"run --scenaro f.yaml", "--scenaro", "run", "--scenario"},
           Case{"paper --boundary-layr 0.1", "--boundary-layr", "paper", "--boundary-layer"},
           Case{"plot dir --figures-olny", "--figures-olny", "plot", "--figures-only"},
           Case{"scenario --kyes", "--kyes", "scenario", "--keys"},
           Case{"check f.yaml --frce", "--frce", "check", "--force"},
           Case{"vehicle --jsno", "--jsno", "vehicle", "--json"},
           Case{"study f.yaml --thread 2", "--thread", "study", "--threads"},
           Case{"study merge --no-plot a b", "--no-plot", "study merge", "--no-plots"},
           Case{"tune f.yaml --max-evaluation=3", "--max-evaluation", "tune", "--max-evaluations"},
       }) {
    const Result r = rovsmc(c.arguments);
    EXPECT_EQ(r.status, 2) << c.arguments << ": " << r.output;
    EXPECT_EQ(r.output, "rovsmc: error: '" + c.option + "' is not an option of `rovsmc " +
                            c.command + "`; did you mean '" + c.closest + "'? (rovsmc " +
                            c.command + " --help)\n")
        << c.arguments;
  }
  // Nothing close: the command's options are listed.
  const Result far = rovsmc("vehicle --zzzzzzzz");
  EXPECT_EQ(far.status, 2);
  EXPECT_NE(
      far.output.find("rovsmc: error: '--zzzzzzzz' is not an option of `rovsmc vehicle`; "
                      "allowed: --help, -h, --scenario, --set, --force, --allow-plugin, --json"),
      std::string::npos)
      << far.output;
  // Other usage errors are the CLI's errors too, with the command's help.
  const Result missing = rovsmc("check");
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.output.rfind("rovsmc: error: ", 0), 0u) << missing.output;
  EXPECT_NE(missing.output.find("(rovsmc check --help)"), std::string::npos) << missing.output;
  const Result value = rovsmc("study f.yaml --samples many");
  EXPECT_EQ(value.status, 2);
  EXPECT_EQ(value.output.rfind("rovsmc: error: ", 0), 0u) << value.output;
  // A negative number is a value, not an option.
  const Result negative = rovsmc("paper --boundary-layer -1");
  EXPECT_EQ(negative.status, 2);
  EXPECT_NE(negative.output.find("--boundary-layer -1: out of range"), std::string::npos)
      << negative.output;
}

// `rovsmc paper` on a scenario without the paper's three controllers names the ones it needs and
// the ones the scenario has.
TEST(Cli, PaperNamesTheControllersItNeeds) {
  const fs::path dir = fresh_dir("paper_controllers");
  const fs::path file =
      write_file(dir, "mine.yaml", "controllers:\n  fast: {preset: antsmc}\n  smc: {}\n");
  const Result r = rovsmc("paper --scenario " + file.string() + " --out " + (dir / "o").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(r.output, "rovsmc: error: " + file.string() +
                          ": controllers: rovsmc paper runs the paper's three controllers, named "
                          "antsmc, ntsmc and smc (Section IV); this scenario has fast, smc "
                          "(missing: antsmc, ntsmc); name them so in its controllers section, or "
                          "run its own controllers with `rovsmc run`\n");
  EXPECT_FALSE(fs::exists(dir / "o"));
}

// Physical sanity warnings: the run goes on (exit 0), each warning on stderr at its key.
TEST(Cli, SanityWarningsNameTheKeyAndTheRule) {
  const fs::path dir = fresh_dir("sanity");
  // Weight given in kgf (5.1 kg, "weight: 5.1"), an added mass copied without its sign, and a
  // nominal model that believes the vehicle neutrally buoyant by 2 N (limit 1.6 N).
  const fs::path file = write_file(dir, "s.yaml",
                                   "vehicle:\n  weight: 5.1\n  buoyancy: 5.5\n"
                                   "  added_mass: {Z_wdot: 2}\n"
                                   "nominal_vehicle: {weight: 40, buoyancy: 40}\n");
  const std::string weight =
      "rovsmc: warning: " + file.string() +
      ":2:11: vehicle.weight: 5.1 N is 1 m/s^2 x mass (5.1 kg); weight is W = m g with g "
      "between 9.7 and 9.9 m/s^2 (49.47 to 50.49 N): a weight in kgf, or a mass in another unit?";
  const std::string added = "rovsmc: warning: " + file.string() +
                            ":4:24: vehicle.added_mass.Z_wdot: 2 is positive; added-mass "
                            "derivatives are SNAME derivatives, negative for a real vehicle";
  // A model 0.4 N off the plant's net buoyancy: ŵ off by up to 0.4 / 13.2 m/s, SMC's heave by
  // as much (beta = alpha = 1), beyond the 0.01-m band.
  const std::string nominal =
      "rovsmc: warning: " + file.string() +
      ":5:41: nominal_vehicle: the nominal model's net buoyancy W_B - W = 0 N differs from the "
      "plant's, 0.4 N, by D = 0.4 N; the observer's heave velocity estimate is then off by up to "
      "D / |Z_w0| = 0.0303 m/s and the steady heave offset up to beta (D / |Z_w0|)^alpha = "
      "0.0303 m for smc, more than simulation.convergence_band (0.01 m) (docs/vehicles.md, \"Net "
      "buoyancy of the nominal model\")\n";
  for (const std::string& command :
       {"check " + file.string(), "scenario --scenario " + file.string(),
        "vehicle --scenario " + file.string(),
        "run --scenario " + file.string() + " " + kShort + " -q --out " + (dir / "o").string()}) {
    const Result r = rovsmc(command);
    EXPECT_EQ(r.status, 0) << command << "\n" << r.output;
    for (const std::string& w : {weight, added, nominal}) {
      EXPECT_NE(r.output.find(w), std::string::npos) << command << "\n" << w << "\n" << r.output;
    }
  }
  // Within the band (a model 0.1 N off): no warning about it.
  const Result near = rovsmc("check " + file.string() + " --set nominal_vehicle.buoyancy=40.3");
  EXPECT_EQ(near.status, 0);
  EXPECT_EQ(near.output.find("net buoyancy"), std::string::npos) << near.output;
  // Without linear heave damping in the model, a mismatch beyond a thruster's limit.
  const Result undamped = rovsmc("check " + file.string() +
                                 " --set nominal_vehicle.linear_damping.Z_w=0 --set "
                                 "nominal_vehicle.buoyancy=38");
  EXPECT_NE(undamped.output.find(
                "rovsmc: warning: --set nominal_vehicle.buoyancy=38: nominal_vehicle: the nominal "
                "model's net buoyancy W_B - W = -2 N differs from the plant's, 0.4 N, by D = 2.4 "
                "N, more than the smallest thrust limit of a thruster (1.6 N)"),
            std::string::npos)
      << undamped.output;
  // The paper's scenario, every shipped scenario and the examples: no warning.
  const fs::path source(ROVSMC_SOURCE_DIR);
  std::vector<std::string> files = {""};
  for (const char* d : {"scenarios", "examples/vehicles"}) {
    for (const auto& e : fs::directory_iterator(source / d)) {
      const std::string name = e.path().filename().string();
      if (std::string(d) == "scenarios" || name.ends_with("_scenario.yaml")) {
        files.push_back(e.path().string());
      }
    }
  }
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 5u);
  for (const std::string& f : files) {
    const Result r = rovsmc(f.empty() ? std::string("vehicle") : "check " + f);
    EXPECT_EQ(r.status, 0) << f << "\n" << r.output;
    EXPECT_EQ(r.output.find("warning"), std::string::npos) << f << "\n" << r.output;
  }
  for (const char* v : {"bluerov2_heavy", "polaris", "examples/vehicles/polaris_layout.yaml",
                        "examples/vehicles/bluerov2_vectored6.yaml"}) {
    const std::string spec =
        std::string(v).find('/') == std::string::npos ? std::string(v) : (source / v).string();
    const Result r = rovsmc("vehicle --set vehicle=" + spec);
    EXPECT_EQ(r.status, 0) << v << "\n" << r.output;
    EXPECT_EQ(r.output.find("warning"), std::string::npos) << v << "\n" << r.output;
  }
  // The 4-thruster example under the paper's 0.8 x model does warn, rightly: 1.01 N buoyant,
  // D = 0.2 N and |Z_w0| = 9.6 kg/s; its SMC run holds heave 12 mm above the reference
  // (docs/vehicles.md, "Net buoyancy of the nominal model").
  const Result minimal =
      rovsmc("vehicle --set vehicle=" + (source / "examples/vehicles/minimal4.yaml").string());
  EXPECT_EQ(minimal.status, 0);
  EXPECT_NE(minimal.output.find("rovsmc: warning: <default scenario>: nominal_scale: the nominal "
                                "model's net buoyancy W_B - W = 0.808 N differs from the "
                                "plant's, 1.01 N, by D = 0.202 N; the observer's heave velocity "
                                "estimate is then off by up to D / |Z_w0| = 0.021 m/s"),
            std::string::npos)
      << minimal.output;
}

TEST(Cli, HelpAndVersionExitZero) {
  EXPECT_EQ(rovsmc("--help").status, 0);
  const Result v = rovsmc("--version");
  EXPECT_EQ(v.status, 0);
  EXPECT_NE(v.output.find("rovsmc"), std::string::npos);
}

TEST(Cli, SampledControllerRunsRoundTripsAndFailsLikeAContinuousOne) {
  // controllers.NAME.rate_hz: same CSV contract; the resolved scenario reproduces the run;
  // a rate whose period is not a whole number of steps exits 2 with the nearest rates; a
  // numerical fault exits 3 with the partial CSV.
  const fs::path a = fresh_dir("sampled_a");
  const fs::path b = fresh_dir("sampled_b");
  const std::string rate = " --set controllers.ntsmc.rate_hz=50";
  const Result r =
      rovsmc("run " + kShort + " -q --controller ntsmc" + rate + " --out " + a.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(lines(read(a / "ntsmc.csv"))[0], kHeader);
  const Result printed = rovsmc("scenario " + kShort + rate);
  ASSERT_EQ(printed.status, 0) << printed.output;
  EXPECT_NE(printed.output.find("    rate_hz: 50\n    substeps: 100\n    integrator: rk4\n"),
            std::string::npos)
      << printed.output;
  const fs::path file = write_file(b, "resolved.yaml", printed.output);
  ASSERT_EQ(rovsmc("run -q --controller ntsmc --scenario " + file.string() + " --out " + b.string())
                .status,
            0);
  EXPECT_EQ(read(a / "ntsmc.csv"), read(b / "ntsmc.csv"));

  const Result bad = rovsmc("run " + kShort + " --set controllers.ntsmc.rate_hz=300");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("nearest: 312.5 or 294.117647059"), std::string::npos) << bad.output;

  const fs::path c = fresh_dir("sampled_fault");
  const Result fault =
      rovsmc("run " + kShort + " --controller smc --set controllers.smc.rate_hz=100" +
             " --set simulation.divergence_limit=0.1 --out " + c.string());
  EXPECT_EQ(fault.status, 3) << fault.output;
  EXPECT_EQ(listing(c), (std::vector<std::string>{"metrics.json", "smc.partial.csv"}));
}

// metrics.json says how each controller ran: continuous, or sampled with its rate, the
// resolved number of sub-steps and their integrator.
TEST(Cli, MetricsRecordHowEachControllerRan) {
  const fs::path dir = fresh_dir("sampling_record");
  const Result r = rovsmc("run " + kShort +
                          " -q --set controllers.ntsmc.rate_hz=50"
                          " --set controllers.smc.rate_hz=100 --set controllers.smc.substeps=7"
                          " --set controllers.smc.integrator=euler --out " +
                          dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string metrics = read(dir / "metrics.json");
  const auto block = [&](const std::string& name) {
    const std::size_t at = metrics.find("\"" + name + "\": {");
    return at == std::string::npos ? std::string() : metrics.substr(at, 200);
  };
  EXPECT_NE(block("antsmc").find("\"sampling\": {\n        \"mode\": \"continuous\"\n      }"),
            std::string::npos)
      << metrics;
  EXPECT_NE(block("ntsmc").find("\"mode\": \"sampled\",\n        \"rate_hz\": 50,\n"
                                "        \"substeps\": 100,\n"
                                "        \"integrator\": \"rk4\"\n"),
            std::string::npos)
      << metrics;
  EXPECT_NE(block("smc").find("\"rate_hz\": 100,\n        \"substeps\": 7,\n"
                              "        \"integrator\": \"euler\"\n"),
            std::string::npos)
      << metrics;
}

// With a sensor the CSV ends with the measured position; a constant bias shows as
// x_meas - x = bias on every row (no noise, no quantization, no delay), and the ideal sensor
// keeps the paper's 42 columns (RunWritesOneCsvPerControllerAndMetrics).
TEST(Cli, SensorRunsLogTheMeasuredPosition) {
  const fs::path dir = fresh_dir("measured");
  const Result r = rovsmc("run " + kShort +
                          " -q --controller antsmc --set sensor.bias=[0.05,0,0,-0.01]"
                          " --out " +
                          dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<std::string> rows = lines(read(dir / "antsmc.csv"));
  ASSERT_EQ(rows.size(), 1u + 1001u);
  EXPECT_EQ(rows[0], std::string(kHeader) + ",x_meas,y_meas,z_meas,psi_meas");
  for (const std::size_t i : {std::size_t{1}, std::size_t{500}, rows.size() - 1}) {
    std::vector<double> v;
    std::stringstream s(rows[i]);
    for (std::string cell; std::getline(s, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 46u) << rows[i];
    EXPECT_NEAR(v[42] - v[1], 0.05, 1e-15) << rows[i];   // x_meas - x
    EXPECT_EQ(v[43], v[2]) << rows[i];                   // y unbiased
    EXPECT_NEAR(v[45] - v[4], -0.01, 1e-15) << rows[i];  // psi_meas - psi
  }
}

// thrusters.allocation from the command line: --set selects WLS, bad values exit 2 naming
// the key, file and line, and log_commands appends f1_cmd..fN_cmd.
TEST(Cli, AllocationKeysAndCommandColumns) {
  const fs::path dir = fresh_dir("allocation");
  const Result ok = rovsmc("check " + std::string(ROVSMC_SOURCE_DIR) +
                           "/scenarios/paper.yaml --set thrusters.allocation.method=wls"
                           " --set thrusters.allocation.dof_weights=[1,1,10,10]");
  EXPECT_EQ(ok.status, 0) << ok.output;
  const fs::path file = write_file(dir, "bad.yaml",
                                   "thrusters:\n  allocation:\n    method: wls\n"
                                   "    gamma: 0\n");
  const Result bad = rovsmc("check " + file.string());
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("bad.yaml:4"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("thrusters.allocation.gamma"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("1e-14 <= gamma <= 1e6"), std::string::npos) << bad.output;
  const Result method = rovsmc("check " + std::string(ROVSMC_SOURCE_DIR) +
                               "/scenarios/paper.yaml --set thrusters.allocation.method=qp");
  EXPECT_EQ(method.status, 2) << method.output;
  EXPECT_NE(method.output.find("thrusters.allocation.method"), std::string::npos) << method.output;
  EXPECT_NE(method.output.find("pseudoinverse, wls"), std::string::npos) << method.output;
  const Result weights = rovsmc("check " + std::string(ROVSMC_SOURCE_DIR) +
                                "/scenarios/paper.yaml --set thrusters.allocation.thrust_weights="
                                "[1,2]");
  EXPECT_EQ(weights.status, 2) << weights.output;
  EXPECT_NE(weights.output.find("2 weights for 5 thrusters"), std::string::npos) << weights.output;

  const Result r = rovsmc("run " + kShort +
                          " -q --controller antsmc --set thrusters.allocation.method=wls"
                          " --set simulation.log_commands=true --out " +
                          dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<std::string> rows = lines(read(dir / "antsmc.csv"));
  EXPECT_EQ(rows[0], std::string(kHeader) + ",f1_cmd,f2_cmd,f3_cmd,f4_cmd,f5_cmd");
  const std::string metrics = read(dir / "metrics.json");
  EXPECT_NE(metrics.find("\"allocation_residual_max\""), std::string::npos);
}

}  // namespace
