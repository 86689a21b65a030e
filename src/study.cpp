// The study runner: one sample's scenario, each controller simulated on it, and the typed
// results (StudyRun) that the reports are made from.
#include "rovsmc/study.hpp"

#include <algorithm>
#include <optional>
#include <thread>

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
    case StudyRun::Status::kInterrupted:
      return "interrupted";
  }
  return "failed";
}

std::optional<StudyRun::Status> parse_status(const std::string& name) {
  for (const auto s : {StudyRun::Status::kOk, StudyRun::Status::kDiverged,
                       StudyRun::Status::kFailed, StudyRun::Status::kInterrupted}) {
    if (name == status_name(s)) return s;
  }
  return std::nullopt;
}

namespace {

// Passes rows on to `log` (if any) and asks `stop` (if any) whether to stop: simulate() polls
// it every kStopPollSteps steps, the mechanism that stops `rovsmc run` on SIGINT.
class StoppableSink final : public LogSink {
 public:
  StoppableSink(LogSink* log, StopRequest stop) : log_(log), stop_(stop) {}
  void write(const LogRow& row) override {
    if (log_ != nullptr) log_->write(row);
  }
  bool stop_requested() const override { return stop_ != nullptr && stop_(); }

 private:
  LogSink* log_;
  StopRequest stop_;
};

StudyRun run_controller(const Scenario& scenario, const Sample& sample, const std::string& name,
                        const ExternalLawFactory* laws, LogSink* sink) {
  StudyRun run;
  run.sample = sample.index;
  run.values = sample.values;
  run.controller = name;
  const NamedController* c = scenario.find(name);
  if (c == nullptr) {
    run.status = StudyRun::Status::kFailed;
    run.reason = "no controller '" + name + "' in the sample's scenario";
    return run;
  }
  try {
    const SimulationResult result = simulate_controller(scenario, *c, laws, sink);
    if (result.ok) {
      run.metrics = result.metrics;
    } else if (result.interrupted) {
      run.status = StudyRun::Status::kInterrupted;
      run.reason = "stopped at t = " + format_double(result.final_time) + " s";
    } else {
      run.status = StudyRun::Status::kDiverged;
      run.reason = describe(result.fault, scenario.simulation.divergence_limit);
    }
  } catch (const std::exception& e) {
    run.status = StudyRun::Status::kFailed;
    run.reason = e.what();
  }
  return run;
}
}  // namespace

SimulationResult simulate_controller(const Scenario& scenario, const NamedController& controller,
                                     const ExternalLawFactory* laws, LogSink* sink) {
  const ClosedLoop loop(scenario.loop_for(controller));
  if (controller.parameters.law_type != LawType::external) {
    return simulate(loop, scenario.initial, scenario.simulation, sink);
  }
  if (laws == nullptr || !*laws) {
    throw std::invalid_argument("controller '" + controller.name +
                                "' has law.type external, and the host supplies no law");
  }
  const std::unique_ptr<ExternalLaw> law =
      (*laws)(controller.name, controller.parameters.plugin.parameters);
  if (law == nullptr) {
    throw std::invalid_argument("controller '" + controller.name + "': the host made no law");
  }
  return simulate(loop, scenario.initial, scenario.simulation, *law, sink);
}

std::vector<StudyRun> run_sample(const Study& study, std::int64_t index, StopRequest stop) {
  const Sample sample = draw_sample(study, index);
  std::vector<StudyRun> runs;
  Scenario scenario;
  try {
    scenario = sample_scenario(study, sample);
  } catch (const ScenarioError& e) {
    for (const std::string& c : study.controllers) {
      runs.push_back({index, sample.values, c, StudyRun::Status::kFailed, e.what(), {}});
    }
    return runs;
  }
  // runs.csv has thruster_columns() per-thruster columns, found at load time from every layout
  // a sweep value or choice gives; a sample with more thrusters (not expected) would not fit.
  if (const std::size_t n = resolved_layout(scenario.loop.thrusters).size();
      n > static_cast<std::size_t>(study.thruster_columns())) {
    const std::string why = "the sample's vehicle has " + std::to_string(n) +
                            " thrusters, more than the " +
                            std::to_string(study.thruster_columns()) +
                            " of runs.csv's columns (found at load time from the base scenario, "
                            "the sweep values and the choices)";
    for (const std::string& c : study.controllers) {
      runs.push_back({index, sample.values, c, StudyRun::Status::kFailed, why, {}});
    }
    return runs;
  }
  // Without a stop request, no sink at all: simulate() then skips the poll and the rows.
  std::optional<StoppableSink> sink;
  if (stop != nullptr) sink.emplace(nullptr, stop);
  for (const std::string& c : study.controllers) {
    if (!runs.empty() && runs.back().status == StudyRun::Status::kInterrupted) {
      runs.push_back({index, sample.values, c, StudyRun::Status::kInterrupted, "not started", {}});
    } else {
      runs.push_back(
          run_controller(scenario, sample, c, study.external_laws.get(), sink ? &*sink : nullptr));
    }
  }
  return runs;
}

std::vector<StudyRun> run_samples(const Study& study, const std::vector<std::int64_t>& samples,
                                  int threads, StopRequest stop,
                                  std::atomic<long long>* runs_done) {
  const auto controllers = static_cast<long long>(study.controllers.size());
  std::vector<std::vector<StudyRun>> results(samples.size());
  std::atomic<std::size_t> next{0};
  const auto stopped = [stop] { return stop != nullptr && stop(); };
  const auto worker = [&] {
    while (!stopped()) {
      const std::size_t j = next.fetch_add(1);
      if (j >= samples.size()) return;
      results[j] = run_sample(study, samples[j], stop);
      if (runs_done != nullptr) runs_done->fetch_add(controllers);
    }
  };
  const int pool_size =
      std::clamp(threads, 1, static_cast<int>(std::max<std::size_t>(1, samples.size())));
  {
    std::vector<std::jthread> pool;
    for (int t = 0; t < pool_size; ++t) pool.emplace_back(worker);
  }
  std::vector<StudyRun> runs;
  for (std::vector<StudyRun>& sample : results) {
    for (StudyRun& run : sample) runs.push_back(std::move(run));
  }
  return runs;
}

bool rerun_with_log(const Study& study, std::int64_t sample, const std::string& controller,
                    const std::string& csv_path, StopRequest stop) {
  const Sample drawn = draw_sample(study, sample);
  const Scenario scenario = sample_scenario(study, drawn);
  CsvLog csv(csv_path, {CsvColumns::of(scenario.loop).thrusters, false});
  StoppableSink sink(&csv, stop);
  const StudyRun run =
      run_controller(scenario, drawn, controller, study.external_laws.get(), &sink);
  if (run.status == StudyRun::Status::kOk) {
    csv.commit();
  } else {
    csv.commit_partial();
  }
  return run.status != StudyRun::Status::kInterrupted;
}

}  // namespace rovsmc
