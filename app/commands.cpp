#include "commands.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "rovsmc/csv_log.hpp"
#include "rovsmc/metrics_json.hpp"
#include "rovsmc/output_file.hpp"
#include "rovsmc/scenario.hpp"
#include "rovsmc/simulation.hpp"

namespace rovsmc::cli {

namespace {

void error(const std::string& message) {
  std::cerr << "rovsmc: error: " << message << '\n';
}

Scenario load(const ScenarioSource& source) {
  return source.file.empty() ? default_scenario_with(source.overrides)
                             : load_scenario(source.file, source.overrides);
}

std::string source_name(const ScenarioSource& source) {
  return source.file.empty() ? std::string("(built-in paper scenario)") : source.file;
}

// The controllers to run, in the order asked; throws ScenarioError for an unknown name.
std::vector<const NamedController*> select(const Scenario& scenario,
                                           const std::vector<std::string>& names) {
  std::vector<const NamedController*> out;
  if (names.empty()) {
    for (const NamedController& c : scenario.controllers) out.push_back(&c);
    return out;
  }
  for (const std::string& name : names) {
    const NamedController* c = scenario.find(name);
    if (c == nullptr) {
      std::vector<std::string> known;
      for (const NamedController& k : scenario.controllers) known.push_back(k.name);
      throw ScenarioError("--controller " + name + ": no such controller in the scenario" +
                          did_you_mean(name, known));
    }
    bool repeated = false;
    for (const NamedController* seen : out) repeated = repeated || seen == c;
    if (!repeated) out.push_back(c);
  }
  return out;
}

}  // namespace

int run_command(const RunOptions& options) {
  Scenario scenario;
  std::vector<const NamedController*> controllers;
  try {
    scenario = load(options.scenario);
    controllers = select(scenario, options.controllers);
  } catch (const ScenarioError& e) {
    error(e.what());
    return kExitBadInput;
  }

  const std::filesystem::path dir(options.out_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    error("cannot create output directory '" + dir.string() + "': " + ec.message());
    return kExitOutputError;
  }

  std::vector<RunRecord> records;
  int status = kExitOk;
  try {
    for (const NamedController* controller : controllers) {
      ClosedLoopParameters parameters = scenario.loop;
      parameters.controller = controller->parameters;
      const ClosedLoop loop(parameters);
      const std::string csv_path = (dir / (controller->name + ".csv")).string();
      const auto start = std::chrono::steady_clock::now();
      CsvLog log(csv_path);
      SimulationResult result = simulate(loop, scenario.initial, scenario.simulation, &log);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (result.ok) {
        log.commit();
        if (!options.quiet) {
          std::printf("%s: wrote %s (%.2f s wall)\n", controller->name.c_str(), csv_path.c_str(),
                      seconds);
        }
      } else {
        const std::string partial = log.commit_partial();
        error(
            "controller '" + controller->name + "' failed numerically at t = " +
            format_double(result.fault.time) + " s: " + state_name(result.fault.state_index) +
            " = " + format_double(result.fault.value) + " (non-finite or beyond " +
            "simulation.divergence_limit = " + format_double(scenario.simulation.divergence_limit) +
            "); rows up to then in " + partial);
        status = kExitNumericalFailure;
      }
      records.push_back({controller->name, std::move(result)});
    }
    const std::string metrics_path = (dir / "metrics.json").string();
    write_file_atomically(
        metrics_path, metrics_json(records, scenario.simulation, source_name(options.scenario)));
    if (!options.quiet) std::printf("wrote %s\n", metrics_path.c_str());
  } catch (const OutputError& e) {
    error(e.what());
    return kExitOutputError;
  }
  return status;
}

int scenario_command(const ScenarioSource& source) {
  try {
    std::cout << to_yaml(load(source));
    return kExitOk;
  } catch (const ScenarioError& e) {
    error(e.what());
    return kExitBadInput;
  }
}

int check_command(const ScenarioSource& source) {
  try {
    const Scenario s = load(source);
    std::string names;
    for (const NamedController& c : s.controllers) names += (names.empty() ? "" : ", ") + c.name;
    const std::int64_t rows = s.simulation.steps() / s.simulation.log_every() + 1;
    std::printf("%s: ok: %zu controller(s) (%s); %lld RK4 steps, %lld log rows each\n",
                source.file.c_str(), s.controllers.size(), names.c_str(),
                static_cast<long long>(s.simulation.steps()), static_cast<long long>(rows));
    return kExitOk;
  } catch (const ScenarioError& e) {
    error(e.what());
    return kExitBadInput;
  }
}

}  // namespace rovsmc::cli
