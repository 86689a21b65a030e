// The study runner: one sample's scenario, each controller simulated on it, and the typed
// results (StudyRun) that the reports are made from.
#include "rovsmc/study.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <system_error>

#include "rovsmc/closed_loop.hpp"
#include "rovsmc/csv_log.hpp"
#include "rovsmc/output_file.hpp"

namespace rovsmc {

const char* status_name(StudyRun::Status status) {
  switch (status) {
    case StudyRun::Status::kOk:
      return "ok";
    case StudyRun::Status::kDiverged:
      return "diverged";
    case StudyRun::Status::kFailed:
      return "failed";
  }
  return "failed";
}

namespace {
StudyRun run_controller(const Scenario& scenario, std::int64_t sample, const std::string& name,
                        LogSink* sink) {
  StudyRun run;
  run.sample = sample;
  run.controller = name;
  const NamedController* c = scenario.find(name);
  if (c == nullptr) {
    run.status = StudyRun::Status::kFailed;
    run.reason = "no controller '" + name + "' in the sample's scenario";
    return run;
  }
  try {
    const ClosedLoop loop(scenario.loop_for(*c));
    const SimulationResult result = simulate(loop, scenario.initial, scenario.simulation, sink);
    if (result.ok) {
      run.metrics = result.metrics;
    } else {
      run.status = StudyRun::Status::kDiverged;
      run.reason = "at t = " + format_double(result.fault.time) +
                   " s: " + state_name(result.fault.state_index) + " = " +
                   format_double(result.fault.value) +
                   " (non-finite or beyond simulation.divergence_limit = " +
                   format_double(scenario.simulation.divergence_limit) + ")";
    }
  } catch (const std::exception& e) {
    run.status = StudyRun::Status::kFailed;
    run.reason = e.what();
  }
  return run;
}
}  // namespace

std::vector<StudyRun> run_sample(const Study& study, std::int64_t index) {
  const Sample sample = draw_sample(study, index);
  std::vector<StudyRun> runs;
  Scenario scenario;
  try {
    scenario = sample_scenario(study, sample);
  } catch (const ScenarioError& e) {
    for (const std::string& c : study.controllers) {
      runs.push_back({index, c, StudyRun::Status::kFailed, e.what(), {}});
    }
    return runs;
  }
  for (const std::string& c : study.controllers) {
    runs.push_back(run_controller(scenario, index, c, nullptr));
  }
  return runs;
}

void rerun_with_log(const Study& study, std::int64_t sample, const std::string& controller,
                    const std::string& csv_path) {
  const Scenario scenario = sample_scenario(study, draw_sample(study, sample));
  CsvLog csv(csv_path);
  const StudyRun run = run_controller(scenario, sample, controller, &csv);
  if (run.status == StudyRun::Status::kOk) {
    csv.commit();
  } else {
    csv.commit_partial();
  }
}

}  // namespace rovsmc
