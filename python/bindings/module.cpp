// The Python module `rovsmc` (pybind11): scenarios, runs as numpy columns, studies and the
// sampled-data kernel, straight from the library (docs/python.md). Nothing here computes: every
// number comes from the library's simulate(), study runner and SampledController, every message
// from its validation, every column name and metric from its lists, every CSV byte from its
// writer.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <algorithm>

#include <filesystem>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "interruptible.hpp"
#include "json_documents.hpp"
#include "number_text.hpp"
#include "rovsmc/csv_log.hpp"
#include "rovsmc/metrics_json.hpp"
#include "rovsmc/output_file.hpp"
#include "rovsmc/plant.hpp"
#include "rovsmc/sampled_controller.hpp"
#include "rovsmc/scenario.hpp"
#include "rovsmc/simulation.hpp"
#include "rovsmc/study.hpp"
#include "rovsmc/vehicle_report.hpp"
#include "tune.hpp"

namespace py = pybind11;

namespace rovsmc::python {

namespace {

// ---------------------------------------------------------------------------------------------
// What the module takes from the library's lists, each in one place.

// The thrusters of a loop: the length of a thrust vector that Python sees.
Eigen::Index thruster_count(const ClosedLoopParameters& loop) {
  return Thrusters(loop.thrusters).count();
}

// A JSON document of the library as Python objects (dicts keep the library's key order).
// A JSON document of the library (json_documents.hpp) as Python values: objects as dicts in the
// document's key order, numbers as int or float as built, non-finite as None (as json_text()
// writes null), without going through the text.
py::object to_python(const detail::Json& j) {
  switch (j.type()) {
    case detail::Json::value_t::object: {
      py::dict d;
      for (const auto& [key, value] : j.items()) d[py::str(key)] = to_python(value);
      return d;
    }
    case detail::Json::value_t::array: {
      py::list l;
      for (const detail::Json& value : j) l.append(to_python(value));
      return l;
    }
    case detail::Json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case detail::Json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case detail::Json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case detail::Json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case detail::Json::value_t::number_float: {
      const double v = j.get<double>();
      return std::isfinite(v) ? py::object(py::float_(v)) : py::none();
    }
    default:
      return py::none();
  }
}

// Exception types the module raises by handle (PyErr_SetObject, raise_from).
py::handle g_diverged;      // rovsmc.SimulationDiverged
py::handle g_study_error;   // rovsmc.StudyError
py::handle g_tuning_error;  // rovsmc.TuningError

// ---------------------------------------------------------------------------------------------
// Scenarios: a parsed Scenario with where it came from, so overrides apply as on the CLI.

struct PyScenario {
  std::optional<std::string> path;  // none: the built-in paper scenario, or `text`
  // load_scenario(text=...) or an unpickled scenario: the YAML text it is parsed from, with
  // relative vehicle file paths from `base_dir` ("": the working directory).
  std::optional<std::string> text;
  std::string base_dir;
  std::vector<std::string> overrides;
  Scenario scenario;
  std::string label;  // the name metrics.json gives the scenario (source_name())
  std::vector<std::string> allowed_plugins;  // load_scenario(allow_plugins=...): WorkLimits

  static PyScenario load(std::optional<std::string> path, std::vector<std::string> overrides,
                         std::vector<std::string> allowed_plugins = {}) {
    PyScenario s{std::move(path), std::nullopt, {}, std::move(overrides), {}, {}, {}};
    s.label = s.path ? *s.path : "(built-in paper scenario)";
    s.allowed_plugins = std::move(allowed_plugins);
    s.parse();
    return s;
  }
  static PyScenario from_text(std::string text, std::string base_dir,
                              std::vector<std::string> overrides, std::string label = kTextName,
                              std::vector<std::string> allowed_plugins = {}) {
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
      throw ScenarioError(std::string(kTextName) +
                          ": the scenario text is empty; give it at least one key, or "
                          "load_scenario() for the paper's built-in scenario");
    }
    PyScenario s{std::nullopt, std::move(text),  std::move(base_dir),       std::move(overrides),
                 {},           std::move(label), std::move(allowed_plugins)};
    s.parse();
    return s;
  }
  PyScenario with_overrides(const std::vector<std::string>& more) const {
    PyScenario s = *this;
    s.overrides.insert(s.overrides.end(), more.begin(), more.end());
    s.parse();
    return s;
  }
  // Pickling: the resolved YAML (to_yaml reads back bit for bit) and the source's name; the
  // unpickled scenario is that text, without path or overrides (they are in the text).
  py::tuple state() const { return py::make_tuple(to_yaml(scenario), label, allowed_plugins); }
  static PyScenario from_state(const py::tuple& t) {
    if (t.size() != 3) throw std::runtime_error("rovsmc.Scenario: bad pickle state");
    return from_text(t[0].cast<std::string>(), "", {}, t[1].cast<std::string>(),
                     t[2].cast<std::vector<std::string>>());
  }
  static constexpr const char* kTextName = "<text>";

  void parse() {
    WorkLimits limits;
    limits.allowed_plugins = allowed_plugins;
    limits.external_laws = true;  // rovsmc.simulate(controller=...) supplies them
    if (text) {
      scenario = parse_scenario_in(*text, kTextName, base_dir, overrides, limits);
    } else {
      scenario =
          path ? load_scenario(*path, overrides, limits) : default_scenario_with(overrides, limits);
    }
  }
  // The name metrics.json gives the scenario, as `rovsmc run` writes it.
  const std::string& source_name() const { return label; }
  std::vector<std::string> controller_names() const {
    std::vector<std::string> names;
    for (const NamedController& c : scenario.controllers) names.push_back(c.name);
    return names;
  }
  const NamedController& controller(const std::string& name) const {
    const NamedController* c = scenario.find(name);
    if (c == nullptr) {
      throw ScenarioError("controller " + name + ": no such controller in the scenario" +
                          did_you_mean(name, controller_names()));
    }
    return *c;
  }
};

// ---------------------------------------------------------------------------------------------
// Runs: the log rows written in place into one (columns x rows) float64 block.

// Rows simulate() logs: every step k < n with k % every == 0, and the end when n % every == 0.
std::size_t logged_rows(const SimulationSettings& settings) {
  const std::int64_t n = settings.steps();
  const std::int64_t every = settings.log_every();
  return static_cast<std::size_t>((n + every - 1) / every + (n % every == 0 ? 1 : 0));
}

class ColumnSink final : public LogSink {
 public:
  ColumnSink(double* block, std::size_t capacity, const CsvColumns& columns,
             const std::atomic<bool>& stop)
      : block_(block),
        capacity_(capacity),
        row_(static_cast<std::size_t>(columns.count())),
        columns_(columns),
        stop_(stop) {}
  void write(const LogRow& row) override {
    if (rows_ == capacity_) return;  // never: the block has a row for every logged instant
    csv_row_values(row, columns_, row_);
    for (std::size_t c = 0; c < row_.size(); ++c) block_[c * capacity_ + rows_] = row_[c];
    ++rows_;
  }
  bool stop_requested() const override { return stop_.load(std::memory_order_relaxed); }
  std::size_t rows() const { return rows_; }

 private:
  double* block_;
  std::size_t capacity_;
  std::vector<double> row_;  // one row's numbers, sized once
  CsvColumns columns_;
  const std::atomic<bool>& stop_;
  std::size_t rows_ = 0;
};

struct PyRun {
  std::string controller;
  std::string status;  // "ok" or "diverged"
  std::vector<std::string> columns;
  py::array_t<double> block;  // (columns, capacity); the first `rows` of each row are the data
  std::size_t rows = 0;
  py::dict data;  // column name -> view of its row of `block`
  py::dict metrics;
  double final_time = 0.0;

  void to_csv(const std::filesystem::path& path) const {
    std::string text;
    for (std::size_t c = 0; c < columns.size(); ++c) text += (c > 0 ? "," : "") + columns[c];
    text += '\n';
    const double* values = block.data();
    const auto capacity = static_cast<std::size_t>(block.shape(1));
    const py::gil_scoped_release release;
    std::vector<double> row(columns.size());
    text.reserve(text.size() + rows * 850);
    for (std::size_t r = 0; r < rows; ++r) {
      for (std::size_t c = 0; c < columns.size(); ++c) row[c] = values[c * capacity + r];
      append_csv_values(text, row);
    }
    write_file_atomically(path.string(), text);
  }
};

py::object make_diverged(const PyRun& run, const SimulationResult& result, double limit) {
  const std::string state = state_name(result.fault.state_index);
  const std::string message =
      "controller '" + run.controller + "' failed numerically " + describe(result.fault, limit);
  py::object error = g_diverged(message);
  error.attr("time") = result.fault.time;
  error.attr("state") = state;
  error.attr("value") = result.fault.value;
  error.attr("run") = py::cast(run);
  return error;
}

// The first exception of a study's or a tuning's Python controllers (or their factory), with
// the controller's name: it stops the work (g_study_stop) and is raised when the work returns.
struct PythonFailure {
  std::mutex mutex;
  std::atomic<bool> failed{false};
  std::optional<py::error_already_set> error;  // held and destroyed with the GIL
  std::string controller;
  std::string what;  // "raised at t = 1.25 s", "could not be made: the factory raised"
  std::atomic<bool>* stop = nullptr;
  // Keeps `e` if it is the first; the GIL held.
  void record(py::error_already_set&& e, const std::string& name, std::string when) {
    {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!error) {
        error.emplace(std::move(e));
        controller = name;
        what = std::move(when);
        failed.store(true);
      }
    }
    if (stop != nullptr) stop->store(true, std::memory_order_relaxed);
  }
  // The error, raised as `type` ("rovsmc.study: ... the Python controller 'pd' raised at t = 1
  // s: ZeroDivisionError: division by zero") from the controller's own exception, which a
  // KeyboardInterrupt is raised as.
  [[noreturn]] void raise(py::handle type, const std::string& call) {
    py::error_already_set e = std::move(*error);
    error.reset();
    if (e.matches(PyExc_KeyboardInterrupt)) throw std::move(e);
    const std::string message = call + ": the Python controller '" + controller + "' " + what +
                                ": " + py::str(e.type().attr("__name__")).cast<std::string>() +
                                ": " + std::string(py::str(e.value()));
    e.restore();
    py::raise_from(type.ptr(), message.c_str());
    throw py::error_already_set();
  }
};

// A Python controller as a run's law (rovsmc.simulate(scenario, controller=f)): f(t, eta, eta_d,
// eta_d_dot, eta_d_ddot), or the object's update(...) with the same arguments (float64 arrays
// of 4), returns tau (4 numbers); its reset(), if any, runs before the run. Called with the GIL
// (the run releases it). An exception stops the run (the fault update_failed) and is raised
// again, unchanged, when the run returns (rethrow()); a non-finite tau is the run's numerical
// fault, as a plugin's. In a study or tuning (python_laws: one per run, on the worker threads)
// the exception is also recorded in the work's PythonFailure, which stops it.
class PythonLaw final : public ExternalLaw {
 public:
  // `failure`, `name`: a study's (the error is recorded there as well, and stops the study).
  explicit PythonLaw(const py::object& controller, PythonFailure* failure = nullptr,
                     std::string name = {})
      : failure_(failure), name_(std::move(name)) {
    update_ =
        py::hasattr(controller, "update") ? py::object(controller.attr("update")) : controller;
    if (!PyCallable_Check(update_.ptr())) {
      const char* law = "a callable f(t, eta, eta_d, eta_d_dot, eta_d_ddot) -> tau";
      throw py::type_error(failure_ != nullptr
                               ? "the factory of the Python controller '" + name_ + "' returned " +
                                     std::string(py::repr(controller)) + ", neither " + law +
                                     " nor an object with such an update()"
                               : std::string("rovsmc.simulate: controller is neither a name, ") +
                                     law + ", nor an object with such an update()");
    }
    if (py::hasattr(controller, "reset")) reset_ = controller.attr("reset");
  }
  // A study's laws go on its worker threads: the Python objects with the GIL.
  ~PythonLaw() override {
    py::gil_scoped_acquire gil;
    update_ = py::object();
    reset_ = py::object();
    error_.reset();
  }
  PythonLaw(const PythonLaw&) = delete;
  PythonLaw& operator=(const PythonLaw&) = delete;
  void reset() noexcept override {
    py::gil_scoped_acquire gil;
    if (!reset_ || failed_) return;
    try {
      reset_();
    } catch (py::error_already_set& e) {
      keep(std::move(e), "raised in reset()");
    }
  }
  PluginResult update(double t, const Vec4& eta, const SignalSample& r) noexcept override {
    PluginResult out;
    out.ok = false;
    out.fault = PluginFault::update_failed;
    py::gil_scoped_acquire gil;
    if (failed_) return out;
    try {
      const auto array = [](const Vec4& v) { return py::array_t<double>(4, v.data()); };
      const py::object value =
          update_(t, array(eta), array(r.value), array(r.rate), array(r.acceleration));
      const auto tau =
          py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
      if (!tau || tau.ndim() != 1 || tau.shape(0) != 4) {
        throw py::value_error("rovsmc.simulate: the controller returned " +
                              std::string(py::str(py::repr(value))) +
                              "; it returns tau, 4 numbers (X, Y, Z [N], N [N m])");
      }
      for (int i = 0; i < 4; ++i) out.tau[i] = tau.at(i);
      out.ok = out.tau.allFinite();
      out.fault = out.ok ? PluginFault::none : PluginFault::non_finite_tau;
      if (!out.ok) out.tau.setZero();
    } catch (py::error_already_set& e) {
      keep(std::move(e), "raised at t = " + format_double(t) + " s");
    } catch (const std::exception& e) {  // the value_error above, or pybind11's casts
      PyErr_SetString(PyExc_ValueError, e.what());
      keep(py::error_already_set(), "failed at t = " + format_double(t) + " s");
    }
    return out;
  }
  // The controller's exception, if it raised one: raised now.
  void rethrow() {
    if (!error_) return;
    error_->restore();
    error_.reset();
    throw py::error_already_set();
  }

 private:
  // The controller's exception: kept for rethrow(), or the study's failure (the GIL held).
  void keep(py::error_already_set&& e, std::string when) {
    if (failure_ != nullptr) {
      failure_->record(std::move(e), name_, std::move(when));
    } else {
      error_.emplace(std::move(e));
    }
    failed_ = true;  // updates fail from now on
  }

  py::object update_;
  py::object reset_;
  std::optional<py::error_already_set> error_;
  bool failed_ = false;
  PythonFailure* failure_ = nullptr;
  std::string name_;
};

// A Python controller's parameters (controllers.NAME.parameters) as its factory gets them: a
// dict of name -> float (one value) or list of floats.
py::dict parameters_dict(const std::vector<PluginParameter>& parameters) {
  py::dict d;
  for (const PluginParameter& p : parameters) {
    if (p.values.size() == 1) {
      d[py::str(p.name)] = p.values[0];
    } else {
      d[py::str(p.name)] = py::cast(p.values);
    }
  }
  return d;
}

// The laws of a study's (or tuning's) law.type external controllers: factory(parameters) per
// run, on the worker threads, with the GIL. Its exception, or the controllers', is recorded in
// `failure` (and stops the work); the run then fails.
std::shared_ptr<const ExternalLawFactory> python_laws(const py::object& factory,
                                                      PythonFailure& failure) {
  if (!PyCallable_Check(factory.ptr())) {
    throw py::type_error(
        "controller= is a factory: a callable factory(parameters: dict) -> controller (a "
        "callable f(t, eta, eta_d, eta_d_dot, eta_d_ddot) -> tau or an object with that "
        "update()), found " +
        std::string(py::repr(factory)));
  }
  auto held = std::make_shared<py::object>(factory);
  const auto laws =
      [held, failure = &failure](
          const std::string& controller,
          const std::vector<PluginParameter>& parameters) -> std::unique_ptr<ExternalLaw> {
    py::gil_scoped_acquire gil;
    try {
      const py::object law = (*held)(parameters_dict(parameters));
      return std::make_unique<PythonLaw>(law, failure, controller);
    } catch (py::error_already_set& e) {
      failure->record(std::move(e), controller, "could not be made: the factory raised");
    } catch (const std::exception& e) {  // PythonLaw's type_error
      PyErr_SetString(PyExc_TypeError, e.what());
      failure->record(py::error_already_set(), controller, "could not be made: the factory failed");
    }
    throw std::runtime_error("the Python controller '" + controller + "' could not be made");
  };
  // The factory released with the GIL (the last holder is the calling thread's).
  return std::shared_ptr<const ExternalLawFactory>(new ExternalLawFactory(laws),
                                                   [](const ExternalLawFactory* f) {
                                                     py::gil_scoped_acquire gil;
                                                     delete f;
                                                   });
}

// Whether `controller` is a factory (a class, or a callable of one argument) rather than the
// law itself (rovsmc.simulate of a scenario's external law takes either).
bool is_factory(const py::object& controller) {
  if (PyType_Check(controller.ptr())) return true;
  if (py::hasattr(controller, "update")) return false;
  try {
    const py::object signature = py::module_::import("inspect").attr("signature")(controller);
    const py::object none = py::none();
    signature.attr("bind")(none);
    try {
      signature.attr("bind")(none, none, none, none, none);
      return false;
    } catch (py::error_already_set&) {
      return true;
    }
  } catch (py::error_already_set&) {
    return false;
  }
}

PyRun simulate_run(const PyScenario& scenario_in, const py::object& controller_in,
                   std::optional<double> log_interval, bool check, std::optional<double> rate_hz,
                   const std::optional<std::string>& python_name) {
  const bool named = py::isinstance<py::str>(controller_in);
  // A Python controller is the law of the scenario's law.type external controller `name`
  // (None: its only one), or else of a new controller `name` (None: "python").
  std::string name = named ? controller_in.cast<std::string>() : python_name.value_or("python");
  if (!named && !python_name) {
    std::vector<std::string> external;
    for (const NamedController& c : scenario_in.scenario.controllers) {
      if (c.parameters.law_type == LawType::external) external.push_back(c.name);
    }
    if (external.size() == 1) name = external[0];
  }
  const NamedController* slot = named ? nullptr : scenario_in.scenario.find(name);
  const bool external = slot != nullptr && slot->parameters.law_type == LawType::external;
  std::vector<std::string> overrides;
  if (log_interval) overrides.push_back("simulation.log_interval=" + format_double(*log_interval));
  std::optional<PythonLaw> python;
  if (named && rate_hz) {
    throw py::value_error(
        "rovsmc.simulate: rate_hz is for a Python controller; a scenario's "
        "controller has its own (controllers." +
        name + ".rate_hz)");
  }
  if (external) {
    // The scenario's slot: the law (or the factory's, given the slot's parameters) at its
    // rate_hz (or `rate_hz`), with its other keys.
    python.emplace(is_factory(controller_in)
                       ? controller_in(parameters_dict(slot->parameters.plugin.parameters))
                       : controller_in);
    if (rate_hz) overrides.push_back("controllers." + name + ".rate_hz=" + format_double(*rate_hz));
  } else if (!named) {
    python.emplace(controller_in);
    // The run's controller: ntsmc's keys (its observer runs beside for the report), the law
    // the callable, at rate_hz (else every plant step), validated as --set would.
    if (scenario_in.scenario.find(name) != nullptr) {
      throw py::value_error("rovsmc.simulate: the scenario has a controller named '" + name +
                            "' already; give the Python controller another name=");
    }
    overrides.push_back("controllers." + name + ".preset=ntsmc");
    if (rate_hz) overrides.push_back("controllers." + name + ".rate_hz=" + format_double(*rate_hz));
  }
  const PyScenario scenario =
      overrides.empty() ? scenario_in : scenario_in.with_overrides(overrides);
  const Scenario& s = scenario.scenario;
  NamedController controller = scenario.controller(name);
  if (python && !external) controller.parameters.law_type = LawType::plugin;
  const ClosedLoop loop(s.loop_for(controller));
  const CsvColumns columns = CsvColumns::of(loop.parameters(), s.simulation);

  PyRun run;
  run.controller = name;
  run.columns = columns.names();
  const std::size_t capacity = logged_rows(s.simulation);
  run.block = py::array_t<double>({run.columns.size(), capacity});
  std::atomic<bool> stop{false};
  ColumnSink sink(run.block.mutable_data(), capacity, columns, stop);
  SimulationResult result = run_interruptible(
      [&] {
        return python ? simulate(loop, s.initial, s.simulation, *python, &sink)
                      : simulate(loop, s.initial, s.simulation, &sink);
      },
      stop);
  if (python) python->rethrow();
  run.rows = sink.rows();
  run.status = result.ok ? "ok" : "diverged";
  run.final_time = result.final_time;
  for (std::size_t c = 0; c < run.columns.size(); ++c) {
    run.data[py::str(run.columns[c])] = py::array_t<double>(
        {run.rows}, {sizeof(double)}, run.block.data() + c * capacity, run.block);
  }
  const RunRecord record{name, result, controller.sampling};
  run.metrics = to_python(detail::metrics_document({record}, s.simulation,
                                                   scenario.source_name())["controllers"][name]);
  if (!result.ok && check) {
    const py::object error = make_diverged(run, result, s.simulation.divergence_limit);
    PyErr_SetObject(g_diverged.ptr(), error.ptr());
    throw py::error_already_set();
  }
  return run;
}

// ---------------------------------------------------------------------------------------------
// Studies.

std::atomic<bool> g_study_stop{false};
bool study_stop_requested() {
  return g_study_stop.load(std::memory_order_relaxed);
}

struct PyStudy {
  Study study;
  std::vector<StudyRun> runs;
  py::dict table;  // runs.csv's columns
  py::object summary;
  py::object thrusters;  // thrusters.json

  void to_csv(const std::filesystem::path& path) const {
    write_file_atomically(path.string(), runs_csv(study, runs));
  }
  void write(const std::filesystem::path& directory) const {
    std::error_code ec;
    std::filesystem::create_directories(directory, ec);
    if (ec) {
      throw OutputError("cannot create output directory '" + directory.string() +
                        "': " + ec.message());
    }
    write_study_outputs(study, runs, directory.string(), false);
  }
};

// A value column as float64 (the doubles the samples ran with) when every value has a number,
// else as str (names, paths, lists: the text runs.csv writes).
py::array value_column(const std::vector<StudyRun>& runs, std::size_t index) {
  const bool numeric = std::all_of(runs.begin(), runs.end(), [&](const StudyRun& run) {
    return run.values[index].number.has_value();
  });
  if (numeric) {
    std::vector<double> numbers;
    for (const StudyRun& run : runs) numbers.push_back(*run.values[index].number);
    return py::array(py::cast(numbers));
  }
  std::vector<std::string> texts;
  for (const StudyRun& run : runs) texts.push_back(run.values[index].text);
  return py::module_::import("numpy").attr("array")(texts, "str");
}

py::dict runs_table(const Study& study, const std::vector<StudyRun>& runs) {
  const std::vector<std::string> values = study.value_columns();
  const std::vector<std::string> metrics = metric_columns(metrics_shape(study));
  py::dict table;
  std::vector<std::int64_t> samples;
  std::vector<std::string> controllers, statuses, reasons;
  std::vector<std::vector<double>> metric_values(metrics.size());
  for (const StudyRun& run : runs) {
    samples.push_back(run.sample);
    controllers.push_back(run.controller);
    statuses.push_back(status_name(run.status));
    reasons.push_back(run.reason);
    const std::vector<std::optional<double>> fields = metric_fields(study, run);
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      metric_values[m].push_back(fields[m].value_or(std::nan("")));  // an empty field: NaN
    }
  }
  const py::object array = py::module_::import("numpy").attr("array");
  table["sample"] = py::array(py::cast(samples));
  for (std::size_t v = 0; v < values.size(); ++v) table[py::str(values[v])] = value_column(runs, v);
  table["controller"] = array(controllers, "str");
  table["status"] = array(statuses, "str");
  table["reason"] = array(reasons, "str");
  for (std::size_t m = 0; m < metrics.size(); ++m) {
    table[py::str(metrics[m])] = py::array(py::cast(metric_values[m]));
  }
  if (py::len(table) != runs_csv_columns(study).size()) {
    throw StudyError("rovsmc.study: internal: the table's columns are not runs.csv's");
  }
  return table;
}

// The limits of a study or tuning file read from Python: its plugins, and external laws when
// a controller factory is given.
WorkLimits python_limits(const std::vector<std::filesystem::path>& allow_plugins,
                         const py::object& controller) {
  WorkLimits limits;
  for (const std::filesystem::path& p : allow_plugins) limits.allowed_plugins.push_back(p.string());
  limits.external_laws = !controller.is_none();
  return limits;
}

PyStudy run_study_unchecked(const std::filesystem::path& path, std::optional<long long> samples,
                            std::optional<int> threads,
                            const std::vector<std::filesystem::path>& allow_plugins,
                            const py::object& controller) {
  PyStudy out;
  out.study = load_study(path.string(), python_limits(allow_plugins, controller));
  PythonFailure failure;
  failure.stop = &g_study_stop;
  if (!controller.is_none()) out.study.external_laws = python_laws(controller, failure);
  if (samples) {
    if (*samples < 1) {
      throw StudyError("samples=" + std::to_string(*samples) +
                       ": out of range; allowed: samples >= 1");
    }
    out.study.samples = *samples;
  }
  if (threads && *threads < 1) {
    throw StudyError("threads=" + std::to_string(*threads) +
                     ": out of range; allowed: threads >= 1 (None: every core)");
  }
  const int pool =
      threads ? *threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::int64_t> indices(static_cast<std::size_t>(out.study.total_samples()));
  for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = static_cast<std::int64_t>(i);
  g_study_stop.store(false);
  out.runs = run_interruptible(
      [&] {
        std::vector<StudyRun> runs = run_samples(out.study, indices, pool, &study_stop_requested);
        sort_runs(out.study, runs);
        return runs;
      },
      g_study_stop);
  out.study.external_laws.reset();
  if (failure.failed) failure.raise(g_study_error, "rovsmc.study");
  out.table = runs_table(out.study, out.runs);
  out.summary = to_python(detail::summary_document(out.study, out.runs, false));
  out.thrusters = to_python(detail::thrusters_document(out.study));
  return out;
}

// Every error of `work` is an Error ("CALL: ..."; a ValueError), whatever raised it inside, but
// for Python's own (KeyboardInterrupt) and a file that cannot be written (OutputError).
template <class Error, class Work>
auto errors_as(const char* call, Work work) -> decltype(work()) {
  try {
    return work();
  } catch (const py::error_already_set&) {
    throw;
  } catch (const Error&) {
    throw;
  } catch (const OutputError&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(std::string(call) + ": " + e.what());
  }
}

PyStudy run_study(const std::filesystem::path& path, std::optional<long long> samples,
                  std::optional<int> threads,
                  const std::vector<std::filesystem::path>& allow_plugins,
                  const py::object& controller) {
  return errors_as<StudyError>("rovsmc.study", [&] {
    return run_study_unchecked(path, samples, threads, allow_plugins, controller);
  });
}

// ---------------------------------------------------------------------------------------------
// Tuning (src/tune.cpp, as `rovsmc tune` drives it in app/tune_command.cpp).

// The tuning file `path` tuned; its law.type external controller's law from `controller`'s
// factory. Writes tuned.yaml, history.csv, summary.json and summary.md in `directory` (when
// given; the .partial names when interrupted) as the command line does. The GIL released.
py::dict run_tune_unchecked(const std::filesystem::path& path,
                            std::optional<std::filesystem::path> directory,
                            std::optional<long long> max_evaluations, std::optional<int> threads,
                            const std::vector<std::filesystem::path>& allow_plugins,
                            const py::object& controller) {
  Tuning tuning = load_tuning(path.string(), python_limits(allow_plugins, controller));
  if (threads && *threads < 1) {
    throw TuningError("threads=" + std::to_string(*threads) +
                      ": out of range; allowed: threads >= 1 (None: every core)");
  }
  if (max_evaluations && !max_evaluations_key().accepts(static_cast<double>(*max_evaluations))) {
    throw TuningError("max_evaluations=" + std::to_string(*max_evaluations) +
                      ": out of range; allowed: " + std::string(max_evaluations_key().allowed));
  }
  PythonFailure failure;
  failure.stop = &g_study_stop;
  if (!controller.is_none()) tuning.study.external_laws = python_laws(controller, failure);
  TuneOptions options;
  options.threads =
      threads ? *threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (max_evaluations) options.max_evaluations = *max_evaluations;
  options.stop = &study_stop_requested;
  if (directory) {
    std::error_code ec;
    std::filesystem::create_directories(*directory, ec);
    if (ec) {
      throw OutputError("cannot create output directory '" + directory->string() +
                        "': " + ec.message());
    }
  }
  g_study_stop.store(false);
  const TuneResult result = run_interruptible(
      [&] {
        TuneResult r = tune(tuning, options);
        // A controller's exception is no result to write; an interruption is (partial).
        if (directory && !failure.failed) write_tune_outputs(tuning, r, directory->string());
        return r;
      },
      g_study_stop);
  tuning.study.external_laws.reset();
  if (failure.failed) failure.raise(g_tuning_error, "rovsmc.tune");
  const std::vector<std::string> columns = tuning.value_columns();
  const Evaluation& best = result.history[result.best];
  const Evaluation& start = result.history.front();
  py::dict values, start_values;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    values[py::str(columns[i])] = best.values[i];
    start_values[py::str(columns[i])] = start.values[i];
  }
  py::dict out;
  out["values"] = values;
  out["start"] = start_values;
  out["objective"] = best.objective;
  out["start_objective"] = start.objective;
  out["feasible"] = best.feasible;
  out["best"] = best.index;
  out["evaluations"] = result.history.size();
  out["stop_reason"] = result.stop_reason;
  out["summary"] = py::module_::import("json").attr("loads")(tune_summary_json(tuning, result));
  return out;
}

py::dict run_tune(const std::filesystem::path& path, std::optional<std::filesystem::path> directory,
                  std::optional<long long> max_evaluations, std::optional<int> threads,
                  const std::vector<std::filesystem::path>& allow_plugins,
                  const py::object& controller) {
  return errors_as<TuningError>("rovsmc.tune", [&] {
    return run_tune_unchecked(path, directory, max_evaluations, threads, allow_plugins, controller);
  });
}

// ---------------------------------------------------------------------------------------------
// The sampled-data kernel.

py::handle g_controller_fault;  // rovsmc.ControllerFault
struct ControllerFault {};      // its C++ tag (raised with PyErr_SetObject, never thrown)

// The names of the flags set in `status`, in bit order (the kernel's names).
py::tuple flag_names(const UpdateStatus& status) {
  py::list names;
  for (const UpdateFlag f : kUpdateFlags) {
    if (status.has(f)) names.append(name(f));
  }
  return py::tuple(names);
}

class PyController {
 public:
  PyController(const PyScenario& scenario_in, const std::string& name,
               std::optional<double> rate_hz, bool raise_on_fault)
      : PyController(with_rate(scenario_in, name, rate_hz), name) {
    raise_on_fault_ = raise_on_fault;
  }

  void reset(const std::optional<Vec4>& eta_hat, const std::optional<Vec4>& nu_hat) {
    kernel_.reset(eta_hat.value_or(initial_.eta_hat), nu_hat.value_or(initial_.nu_hat));
  }
  py::tuple update(double t, const Vec4& y, const Vec4& eta_d, const Vec4& eta_d_dot,
                   const Vec4& eta_d_ddot) {
    const SampledControllerResult& r = kernel_.update(t, y, eta_d, eta_d_dot, eta_d_ddot);
    if (raise_on_fault_ && !r.status.ok()) {
      // After the update: its safe command is in `last`, the kernel has moved on.
      const py::tuple flags = flag_names(r.status);
      std::string text;
      for (const py::handle f : flags) text += (text.empty() ? "" : ", ") + f.cast<std::string>();
      py::object error =
          g_controller_fault("Controller.update at t = " + format_double(r.time) + " s: " + text +
                             " (the safe command it computed is in last)");
      error.attr("flags") = flags;
      error.attr("time") = r.time;
      error.attr("result") = last();
      PyErr_SetObject(g_controller_fault.ptr(), error.ptr());
      throw py::error_already_set();
    }
    return py::make_tuple(py::array_t<double>(thrusters_, r.command.data()),
                          py::array_t<double>(4, r.eta_hat.data()),
                          py::array_t<double>(4, r.nu_hat.data()));
  }
  py::dict last() const {
    const SampledControllerResult& r = kernel_.result();
    py::dict d;
    d["time"] = r.time;
    d["command"] = py::array_t<double>(thrusters_, r.command.data());
    d["tau"] = r.tau;
    d["eta_hat"] = r.eta_hat;
    d["nu_hat"] = r.nu_hat;
    d["sliding_variable"] = r.sliding_variable;
    d["switching_gain"] = r.switching_gain;
    d["gamma2"] = r.gamma2;
    d["status"] = flag_names(r.status);
    return d;
  }
  // B, eq. (7): the body force (X, Y, Z, N) of the thrusters' forces, 4 x thrusters.
  Eigen::MatrixXd allocation_matrix() const {
    return Thrusters(kernel_.parameters().thrusters).allocation_matrix().leftCols(thrusters_);
  }
  const SampledControllerParameters& parameters() const { return kernel_.parameters(); }
  long long updates() const { return kernel_.updates(); }
  Eigen::Index thrusters() const { return thrusters_; }
  bool raise_on_fault_ = false;  // update() raises ControllerFault when a flag is set

 private:
  PyController(const PyScenario& scenario, const std::string& name)
      : kernel_(parameters_of(scenario, name)),
        initial_(scenario.scenario.initial),
        thrusters_(thruster_count(scenario.scenario.loop)) {
    reset(std::nullopt, std::nullopt);
  }
  // A continuous controller runs at the kernel's default rate; either way the rate goes through
  // the scenario's validation (a multiple of the step), as `--set controllers.NAME.rate_hz=R`.
  static PyScenario with_rate(const PyScenario& scenario, const std::string& name,
                              std::optional<double> rate_hz) {
    const NamedController& c = scenario.controller(name);
    if (!c.parameters.paper_composition()) {
      throw ScenarioError("controllers." + name + ": " + kernel_composition_refusal(c.parameters));
    }
    if (!rate_hz && c.sampling.sampled()) return scenario;
    const double rate = rate_hz.value_or(1.0 / SampledControllerParameters{}.period);
    return scenario.with_overrides({"controllers." + name + ".rate_hz=" + format_double(rate)});
  }
  static SampledControllerParameters parameters_of(const PyScenario& scenario,
                                                   const std::string& name) {
    return sampled_controller_parameters(scenario.scenario.loop_for(scenario.controller(name)),
                                         scenario.scenario.simulation.step);
  }

  SampledController kernel_;
  InitialConditions initial_;
  Eigen::Index thrusters_;
};

// ---------------------------------------------------------------------------------------------
// The scenario's plant (plant.hpp), stepped from Python with held thruster commands.

// A vector of the four DOF as a new float64 array.
py::array_t<double> dof_array(const Vec4& v) {
  return py::array_t<double>(4, v.data());
}

// The ValueError of a bad time t [s] given to Scenario.reference / disturbance.
void check_time(const char* function, double t) {
  if (!std::isfinite(t)) {
    throw py::value_error(std::string(function) + ": t = " + detail::shortest_text(t) +
                          " is not finite; allowed: a finite time [s]");
  }
}

// B of the scenario's thrusters, 4 x thrusters.
Eigen::MatrixXd scenario_allocation_matrix(const PyScenario& s) {
  const Thrusters t(s.scenario.loop.thrusters);
  return t.allocation_matrix().leftCols(t.count());
}

class PyPlant {
 public:
  explicit PyPlant(const PyScenario& s)
      // loop_for: the loop with the run's horizon (the current's knots cover the duration).
      : plant_(s.scenario.loop_for(NamedController{}), s.scenario.initial,
               s.scenario.simulation.step),
        name_(s.source_name()),
        thrusters_(plant_.thrusters().count()) {}

  // `dt` [s], a whole number of steps, with `thrust` [N] per thruster held; refuses what the
  // plant cannot take before it moves.
  void step(double dt, const Eigen::Ref<const Eigen::VectorXd>& thrust) {
    check_idle();
    if (thrust.size() != thrusters_) {
      throw py::value_error("Plant.step: thrust has " + std::to_string(thrust.size()) +
                            " entries; the scenario's vehicle has " + std::to_string(thrusters_) +
                            " thrusters (u1..u" + std::to_string(thrusters_) +
                            "): give one command [N] per thruster");
    }
    for (Eigen::Index i = 0; i < thrusters_; ++i) {
      if (!std::isfinite(thrust[i])) {
        throw py::value_error("Plant.step: thrust[" + std::to_string(i) +
                              "] = " + detail::shortest_text(thrust[i]) +
                              " is not finite; allowed: a finite command [N] per thruster (it is "
                              "clamped to the thruster's limits)");
      }
    }
    const double h = plant_.step_size();
    const std::optional<std::int64_t> steps = plant_.steps_in(dt);
    if (!steps) {
      const std::string allowed = "; allowed: dt = n * simulation.step = n * " +
                                  detail::shortest_text(h) + " s, n = 1, 2, ... (" +
                                  std::string(kWholeStepsRule) + ")";
      if (!std::isfinite(dt) || !(dt > 0.0) || dt / h > 0x1p53) {  // (2^53: steps_in's limit)
        throw py::value_error("Plant.step: dt = " + detail::shortest_text(dt) +
                              " s is out of range" + allowed);
      }
      throw py::value_error(
          "Plant.step: dt = " + detail::shortest_text(dt) +
          " s is not an integer multiple of simulation.step = " + detail::shortest_text(h) +
          " s (" + detail::rounded_text(dt / h) + " steps)" + allowed);
    }
    ThrustVector command = ThrustVector::Zero();
    command.head(thrusters_) = thrust;
    if (*steps < kLongSteps) {
      plant_.steps(command, *steps);
      return;
    }
    // A long step as simulate(): on a worker thread with the GIL released, stopped at a whole
    // step on Ctrl-C (KeyboardInterrupt); meanwhile the plant refuses other calls (plant()).
    std::atomic<bool> stop{false};
    busy_.store(true);
    try {
      run_interruptible(
          [&] {
            for (std::int64_t i = 1; i <= *steps; ++i) {
              plant_.step(command);
              if (i % kStopPollSteps == 0 && stop.load(std::memory_order_relaxed)) break;
            }
            return 0;
          },
          stop);
    } catch (...) {
      busy_.store(false);
      throw;
    }
    busy_.store(false);
  }
  void reset() {
    check_idle();
    plant_.reset();
  }
  // The plant, unless a long step() runs in another Python thread (RuntimeError).
  const Plant& plant() const {
    check_idle();
    return plant_;
  }
  Eigen::Index thrusters() const { return thrusters_; }
  Eigen::VectorXd thrust() const { return plant().state().thrust().head(thrusters_); }
  Eigen::VectorXd command() const { return plant().command().head(thrusters_); }
  std::string repr() const {
    return "<rovsmc.Plant " + name_ + ": " + std::to_string(thrusters_) +
           " thrusters, t = " + detail::shortest_text(plant().time()) + " s, step " +
           detail::shortest_text(plant().step_size()) + " s>";
  }

 private:
  // From this many steps (about 10 ms of work) step() releases the GIL.
  static constexpr std::int64_t kLongSteps = 1 << 15;
  void check_idle() const {
    if (busy_.load()) {
      throw std::runtime_error(
          "rovsmc.Plant: a step() of this plant is running in another thread; wait for it");
    }
  }
  std::atomic<bool> busy_{false};
  Plant plant_;
  std::string name_;
  Eigen::Index thrusters_;
};

// ---------------------------------------------------------------------------------------------
// The module's Python names, one group per function.

void define_errors(py::module_& m) {
  py::register_exception<ScenarioError>(m, "ScenarioError", PyExc_ValueError);
  g_study_error = py::register_exception<StudyError>(m, "StudyError", PyExc_ValueError);
  g_tuning_error = py::register_exception<TuningError>(m, "TuningError", PyExc_ValueError);
  py::register_exception<OutputError>(m, "OutputError", PyExc_OSError);
  static py::exception<NumericalFault> diverged(m, "SimulationDiverged", PyExc_RuntimeError);
  g_diverged = diverged;
  diverged.doc() =
      "A run stopped by a numerical fault. Attributes: time [s], state (the component's name, "
      "e.g. 'u_hat'), value (its value), run (the partial Run, status 'diverged').";
  m.attr("ScenarioError").attr("__doc__") =
      "A scenario that cannot be read, parsed or validated, or a bad override: the message is "
      "the command line's (file:line:col: key: value is out of range; allowed: ...).";
  m.attr("StudyError").attr("__doc__") =
      "A study that cannot be read, is invalid or fails (rovsmc.study raises no other error but "
      "OutputError and KeyboardInterrupt).";
  m.attr("OutputError").attr("__doc__") = "A file that cannot be written.";
  m.attr("TuningError").attr("__doc__") =
      "A tuning file that cannot be read, is invalid or fails (rovsmc.tune raises no other "
      "error but OutputError and KeyboardInterrupt).";
}

void define_scenarios(py::module_& m) {
  py::class_<PyScenario>(m, "Scenario",
                         "A validated scenario (scenarios/*.yaml): time grid, vehicle, thrusters, "
                         "reference, disturbance, sensor and the controllers to compare.")
      .def_property_readonly(
          "path", [](const PyScenario& s) { return s.path; },
          "The scenario file, or None for the built-in paper scenario.")
      .def_property_readonly(
          "overrides", [](const PyScenario& s) { return s.overrides; },
          "The KEY.PATH=VALUE overrides applied, in order.")
      .def_property_readonly("controllers", &PyScenario::controller_names,
                             "The controllers' names, in file order.")
      .def_property_readonly(
          "duration", [](const PyScenario& s) { return s.scenario.simulation.duration; },
          "simulation.duration [s].")
      .def_property_readonly(
          "step", [](const PyScenario& s) { return s.scenario.simulation.step; },
          "simulation.step, the RK4 step [s].")
      .def_property_readonly(
          "log_interval", [](const PyScenario& s) { return s.scenario.simulation.log_interval; },
          "simulation.log_interval, the time between rows of a Run [s].")
      .def(
          "to_yaml", [](const PyScenario& s) { return to_yaml(s.scenario); },
          "The scenario as YAML with every key explicit (what `rovsmc scenario` prints).")
      .def("with_overrides", &PyScenario::with_overrides, py::arg("overrides"),
           "A new Scenario: this one's source with its overrides and then `overrides` "
           "(each 'KEY.PATH=VALUE', as --set) applied. Raises ScenarioError.")
      .def_property_readonly(
          "vehicle",
          [](const PyScenario& s) {
            return to_python(
                detail::vehicle_report_document(s.scenario.loop.plant, s.scenario.loop.thrusters));
          },
          "dict: the resolved vehicle (the plant) as `rovsmc vehicle --json` prints it: frame, "
          "vehicle (the scenario's vehicle keys and values), vehicle_units, inertia, "
          "net_buoyancy, saturate, thrusters, allocation_matrix, allocation_pseudoinverse, "
          "rank, dof_range.")
      .def_property_readonly(
          "thrusters",
          [](const PyScenario& s) {
            return to_python(detail::vehicle_report_document(
                s.scenario.loop.plant, s.scenario.loop.thrusters)["thrusters"]);
          },
          "list of dicts, one per thruster in order (u1, u2, ...): name, position [m], direction "
          "(unit, body frame), max_forward, max_backward [N], time_constant [s].")
      .def_property_readonly(
          "allocation_matrix", &scenario_allocation_matrix,
          "B of eq. (7), 4 x thrusters: the body force and moment (X, Y, Z, N) [N, N m] of "
          "thruster forces f [N] is B @ f. Also called B.")
      .def_property_readonly("B", &scenario_allocation_matrix, "allocation_matrix.")
      .def_property_readonly(
          "initial",
          [](const PyScenario& s) {
            py::dict d;
            d["eta"] = dof_array(s.scenario.initial.eta);
            d["nu"] = dof_array(s.scenario.initial.nu);
            d["eta_hat"] = dof_array(s.scenario.initial.eta_hat);
            d["nu_hat"] = dof_array(s.scenario.initial.nu_hat);
            return d;
          },
          "dict of the initial values: eta [m, rad], nu [m/s, rad/s] (the plant's), eta_hat, "
          "nu_hat (the observer's).")
      .def(
          "reference",
          [](const PyScenario& s, double t) {
            check_time("Scenario.reference", t);
            const SignalSample r = SineSignal(s.scenario.loop.reference).sample(t);
            return py::make_tuple(dof_array(r.value), dof_array(r.rate), dof_array(r.acceleration));
          },
          py::arg("t"),
          "(eta_d, eta_d_dot, eta_d_ddot) at time t [s], earth-fixed [m, rad, /s, /s^2]: the "
          "reference signal the simulation gives its controllers (a sampled one gets exactly "
          "these numbers at its samples).")
      .def(
          "disturbance",
          [](const PyScenario& s, double t) {
            check_time("Scenario.disturbance", t);
            return dof_array(SineSignal(s.scenario.loop.disturbance).value(t));
          },
          py::arg("t"),
          "d(t), the earth-fixed disturbance [N, N, N, N m] at time t [s] that the plant feels "
          "(rotated into the body frame by the heading).")
      .def(py::pickle([](const PyScenario& s) { return s.state(); }, &PyScenario::from_state))
      .def("__repr__", [](const PyScenario& s) {
        std::string names;
        for (const std::string& c : s.controller_names()) names += (names.empty() ? "" : ", ") + c;
        return "<rovsmc.Scenario " + s.source_name() + ": " +
               std::to_string(Thrusters(s.scenario.loop.thrusters).count()) + " thrusters, " +
               std::to_string(s.scenario.controllers.size()) + " controller(s) (" + names + "), " +
               detail::shortest_text(s.scenario.simulation.duration) + " s at step " +
               detail::shortest_text(s.scenario.simulation.step) + " s>";
      });

  m.def(
      "load_scenario",
      [](const std::optional<std::filesystem::path>& path, std::vector<std::string> overrides,
         const std::optional<std::string>& text,
         const std::optional<std::filesystem::path>& base_dir,
         const std::vector<std::filesystem::path>& allow_plugins) {
        std::vector<std::string> allowed;
        for (const std::filesystem::path& p : allow_plugins) allowed.push_back(p.string());
        if (text) {
          if (path) {
            throw py::value_error("load_scenario: give path or text=, not both");
          }
          return PyScenario::from_text(*text, base_dir ? base_dir->string() : "",
                                       std::move(overrides), PyScenario::kTextName,
                                       std::move(allowed));
        }
        if (base_dir) {
          throw py::value_error(
              "load_scenario: base_dir= is for text=; a file's relative vehicle paths start at "
              "its own directory");
        }
        return PyScenario::load(path ? std::optional<std::string>(path->string()) : std::nullopt,
                                std::move(overrides), std::move(allowed));
      },
      py::arg("path") = py::none(), py::arg("overrides") = std::vector<std::string>{},
      py::kw_only(), py::arg("text") = py::none(), py::arg("base_dir") = py::none(),
      py::arg("allow_plugins") = std::vector<std::filesystem::path>{},
      "Reads the scenario file `path` (None: the built-in paper scenario, scenarios/paper.yaml), "
      "or parses the YAML `text` instead (error locations read '<text>:LINE:COL'; a relative "
      "vehicle file path in it starts at `base_dir`, default the working directory), and "
      "applies `overrides` ('KEY.PATH=VALUE', as --set) in order. A scenario naming a "
      "plugin law (controllers.NAME.plugin) loads only a library listed in `allow_plugins` "
      "(as --allow-plugin; docs/plugins.md). Raises ScenarioError with the command line's "
      "message.");
}

void define_runs(py::module_& m) {
  py::class_<PyRun>(m, "Run", "The log and metrics of one simulated controller.")
      .def_readonly("controller", &PyRun::controller, "The controller's name.")
      .def_readonly("status", &PyRun::status, "'ok', or 'diverged' (a numerical fault).")
      .def_readonly("data", &PyRun::data,
                    "dict: CSV column name ('t', 'x', ..., 'u1', ...) -> float64 array, one value "
                    "per log row, keyed and ordered exactly like `rovsmc run`'s CSV header.")
      .def_readonly("metrics", &PyRun::metrics,
                    "dict: the controller's entry in metrics.json (status, sampling, "
                    "simulated_time and every metric; NaN written as null is None).")
      .def_readonly("columns", &PyRun::columns, "The column names, in CSV order.")
      .def_readonly("final_time", &PyRun::final_time, "Where the run ended [s].")
      .def_property_readonly(
          "array",
          [](const PyRun& r) {
            return r.block[py::make_tuple(py::ellipsis(),
                                          py::slice(0, static_cast<py::ssize_t>(r.rows), 1))];
          },
          "The data as one (columns, rows) float64 array; data's arrays are its rows.")
      .def("to_csv", &PyRun::to_csv, py::arg("path"),
           "Writes the run as `rovsmc run` writes NAME.csv, byte for byte (atomically). "
           "Raises OutputError.")
      .def("__len__", [](const PyRun& r) { return r.rows; })
      .def("__repr__", [](const PyRun& r) {
        return "<rovsmc.Run " + r.controller + ": " + r.status + ", " + std::to_string(r.rows) +
               " rows x " + std::to_string(r.columns.size()) + " columns>";
      });

  m.def("simulate", &simulate_run, py::arg("scenario"), py::arg("controller"),
        py::arg("log_interval") = py::none(), py::arg("check") = true, py::kw_only(),
        py::arg("rate_hz") = py::none(), py::arg("name") = py::none(),
        "Simulates `controller` (a name in scenario.controllers) on `scenario`, as `rovsmc run` "
        "does, and returns a Run. `controller` may instead be your own: a callable f(t, eta, "
        "eta_d, eta_d_dot, eta_d_ddot) -> tau (float64 arrays of 4 in; 4 numbers out, body X, "
        "Y, Z [N], N [N m]) or an object with that update() and an optional reset(), run at "
        "`rate_hz` (default: every plant step) as the law of a controller `name` (None: "
        "'python') with ntsmc's other keys (docs/python.md); or, for the scenario's law.type "
        "external controller `name` (None: its only one), that law or a factory(parameters) "
        "-> law given the slot's parameters. Its exception stops the run and is raised. "
        "`log_interval` "
        "[s] replaces simulation.log_interval "
        "(validated like --set). A numerical fault raises SimulationDiverged (with the partial "
        "Run); with check=False the Run is returned with status 'diverged'. The GIL is released "
        "while it runs; Ctrl-C stops it within a fraction of a second (KeyboardInterrupt).");
}

void define_studies(py::module_& m) {
  py::class_<PyStudy>(m, "StudyResult", "The runs and summary of a robustness study.")
      .def_readonly("runs", &PyStudy::table,
                    "dict: runs.csv's columns -> numpy arrays (sample, the drawn values, "
                    "controller, status, reason, then every metric; NaN unless status is 'ok').")
      .def_readonly("summary", &PyStudy::summary, "dict: summary.json.")
      .def_readonly("thrusters", &PyStudy::thrusters,
                    "dict: thrusters.json (thruster_columns, the base's thruster names, and "
                    "those of every sweep value or choice that gives another vehicle).")
      .def("to_csv", &PyStudy::to_csv, py::arg("path"),
           "Writes runs.csv as `rovsmc study` does, byte for byte.")
      .def("write", &PyStudy::write, py::arg("directory"),
           "Writes runs.csv, summary.json, summary.md and thrusters.json in `directory` (no "
           "worst-run series, no figures).")
      .def("__len__", [](const PyStudy& s) { return s.runs.size(); });

  m.def("study", &run_study, py::arg("path"), py::arg("samples") = py::none(),
        py::arg("threads") = py::none(), py::kw_only(),
        py::arg("allow_plugins") = std::vector<std::filesystem::path>{},
        py::arg("controller") = py::none(),
        "Runs the study file `path` (studies/*.yaml, docs/studies.md) as `rovsmc study` does: "
        "`samples` replaces the file's count, `threads` (None: every core) runs samples in "
        "parallel with the same results; `allow_plugins` as in load_scenario. `controller`: "
        "the law of the study's law.type external controllers, a factory(parameters) -> "
        "controller (as simulate() takes) called once per run with the sample's "
        "controllers.NAME.parameters (dict of float or list); an exception in it or in the "
        "controller stops the study with a StudyError naming both. Returns a StudyResult. Raises "
        "StudyError (a bad file, "
        "samples or threads, or any other failure of the study); Ctrl-C stops it "
        "(KeyboardInterrupt).");
}

void define_tune(py::module_& m) {
  m.def("tune", &run_tune, py::arg("path"), py::arg("directory") = py::none(), py::kw_only(),
        py::arg("max_evaluations") = py::none(), py::arg("threads") = py::none(),
        py::arg("allow_plugins") = std::vector<std::filesystem::path>{},
        py::arg("controller") = py::none(),
        "Tunes with the tuning file `path` (tunings/*.yaml, docs/tuning.md) as `rovsmc tune` "
        "does, and writes tuned.yaml, history.csv, summary.json and summary.md in `directory` "
        "when given (atomically; the .partial names when interrupted). `controller`: the law "
        "of the file's law.type external controller, a factory(parameters) -> controller (as "
        "study() takes), so that its keys controllers.NAME.parameters.P can be tuned. "
        "`max_evaluations` replaces the file's budget, `threads` (None: every core) gives the "
        "same result for any count. Returns a dict: values (the best point, per value "
        "column), start, objective, start_objective, feasible, best (its evaluation index), "
        "evaluations, stop_reason, summary (summary.json). Raises TuningError (a bad file, a "
        "failure, an exception of the controller naming it), OutputError; Ctrl-C stops it "
        "(KeyboardInterrupt, after the partial outputs are written).");
}

void define_controller(py::module_& m) {
  static py::exception<ControllerFault> fault(m, "ControllerFault", PyExc_RuntimeError);
  g_controller_fault = fault;
  fault.doc() =
      "Raised by Controller.update with raise_on_fault=True when the kernel replaced something "
      "(docs/kernel.md, 'Bad inputs'), after the update. Attributes: flags (the names, as "
      "last['status']), time [s], result (the update's last dict, with its safe command).";
  py::class_<PyController>(m, "Controller",
                           "The sampled-data kernel (sampled_controller.hpp) of a scenario's "
                           "controller, for hardware-in-the-loop and learning loops: once per "
                           "period T, update() with the measured position returns the thruster "
                           "command to hold until the next update.")
      .def(py::init<const PyScenario&, const std::string&, std::optional<double>, bool>(),
           py::arg("scenario"), py::arg("controller"), py::arg("rate_hz") = py::none(),
           py::arg("raise_on_fault") = false,
           "The kernel of `controller` in `scenario`: its nominal model, thrusters and gains, at "
           "its rate_hz (or `rate_hz`; a continuous controller runs at 100 Hz, the kernel's "
           "default), its substeps and integrator; reset to the scenario's initial estimates. "
           "raise_on_fault=True: update() raises ControllerFault when it replaced something.")
      .def("reset", &PyController::reset, py::arg("eta_hat") = py::none(),
           py::arg("nu_hat") = py::none(),
           "Back to the start with the estimate (eta_hat, nu_hat) (None: the scenario's initial "
           "values); the next update is a first one.")
      .def("update", &PyController::update, py::arg("t"), py::arg("y"), py::arg("eta_d"),
           py::arg("eta_d_dot"), py::arg("eta_d_ddot"),
           "One control period at time t [s] with the measured position y (x, y, z, psi) "
           "[m, rad] and the reference with its derivatives. Returns (command [N] per thruster, "
           "eta_hat, nu_hat) as float64 arrays. Any values: a NaN, an inf or a magnitude beyond "
           "1e9 is replaced (docs/kernel.md, 'Bad inputs'), the command stays finite and "
           "last['status'] names what was replaced; with raise_on_fault, ControllerFault.")
      .def_property_readonly("last", &PyController::last,
                             "dict of the latest update's result: time, command, tau, eta_hat, "
                             "nu_hat, sliding_variable, switching_gain, gamma2, status (a tuple "
                             "of flag names, () when every input was used as given).")
      .def_readwrite("raise_on_fault", &PyController::raise_on_fault_,
                     "True: update() raises ControllerFault when it replaced something.")
      .def_property_readonly(
          "period", [](const PyController& c) { return c.parameters().period; },
          "The control period T [s].")
      .def_property_readonly(
          "substeps", [](const PyController& c) { return c.parameters().substeps; },
          "Sub-steps per period.")
      .def_property_readonly(
          "integrator",
          [](const PyController& c) { return std::string(name(c.parameters().integrator)); },
          "'rk4' or 'euler'.")
      .def_property_readonly("thrusters", &PyController::thrusters, "Number of thrusters.")
      .def_property_readonly("allocation_matrix", &PyController::allocation_matrix,
                             "B of eq. (7), 4 x thrusters: the body force and moment (X, Y, Z, "
                             "N) [N, N m] of thruster forces f [N] is B @ f.")
      .def_property_readonly("updates", &PyController::updates, "Updates since the last reset.");
}

void define_plant(py::module_& m) {
  py::class_<PyPlant>(
      m, "Plant",
      "The scenario's true plant (plant.hpp): its vehicle, its thrusters with their "
      "first-order lag and limits, and its disturbance d(t), stepped with held "
      "thruster commands. The same right-hand side, RK4 step, time grid and time "
      "signals as simulate(): driven at the samples by the commands of the "
      "scenario's sampled Controller, it gives simulate()'s trajectory bit for bit.")
      .def(py::init<const PyScenario&>(), py::arg("scenario"),
           "The plant of `scenario` at its initial eta and nu, thrust zero, t = 0.")
      .def("reset", &PyPlant::reset,
           "Back to t = 0 at the scenario's initial eta and nu, thrust "
           "zero.")
      .def("step", &PyPlant::step, py::arg("dt"), py::arg("thrust"),
           "Advances the plant by dt [s], a whole number of simulation.step (one RK4 step each), "
           "with `thrust` (one command [N] per thruster) held: each command is clamped to its "
           "thruster's [max_backward, max_forward] (when thrusters.saturate) and the actual "
           "forces follow it with the lag time_constant. Raises ValueError for a thrust of "
           "another length, a non-finite command, a dt that is not finite, not > 0 or not a "
           "multiple of the step; nothing moves then. A step of 32768 RK4 steps or more releases "
           "the GIL and stops on Ctrl-C at a whole step (KeyboardInterrupt).")
      .def_property_readonly(
          "eta", [](const PyPlant& p) { return dof_array(p.plant().state().eta()); },
          "Earth-fixed position (x, y, z, psi) [m, m, m, rad], the true one.")
      .def_property_readonly(
          "nu", [](const PyPlant& p) { return dof_array(p.plant().state().nu()); },
          "Body-fixed velocity (u, v, w, r) [m/s, m/s, m/s, rad/s].")
      .def_property_readonly("thrust", &PyPlant::thrust,
                             "The thrusters' actual (lagged) forces f [N], one per thruster: "
                             "simulate()'s columns u1..uN.")
      .def_property_readonly("command", &PyPlant::command,
                             "The command the last step held, after clamping [N] (zero after "
                             "reset).")
      .def_property_readonly(
          "time", [](const PyPlant& p) { return p.plant().time(); },
          "t [s] on the scenario's time grid (simulate()'s t of the same step).")
      .def_property_readonly(
          "steps", [](const PyPlant& p) { return p.plant().step_count(); },
          "RK4 steps since the last reset.")
      .def_property_readonly(
          "step_size", [](const PyPlant& p) { return p.plant().step_size(); },
          "The RK4 step, simulation.step [s].")
      .def_property_readonly("thrusters", &PyPlant::thrusters, "Number of thrusters.")
      .def("__repr__", &PyPlant::repr);
}

// __repr__ of the classes defined above whose definitions are left as they are.
void define_reprs(py::module_& m) {
  const py::object controller = m.attr("Controller");
  controller.attr("__repr__") = py::cpp_function(
      [](const PyController& c) {
        const SampledControllerParameters& p = c.parameters();
        return "<rovsmc.Controller " + detail::rounded_text(1.0 / p.period) + " Hz, " +
               std::to_string(p.substeps) + " " + name(p.integrator) + " sub-steps, " +
               std::to_string(c.thrusters()) + " thrusters, " + std::to_string(c.updates()) +
               " updates>";
      },
      py::is_method(controller));
  const py::object study = m.attr("StudyResult");
  study.attr("__repr__") = py::cpp_function(
      [](const PyStudy& s) {
        std::size_t ok = 0;
        for (const StudyRun& run : s.runs) ok += run.status == StudyRun::Status::kOk ? 1 : 0;
        return "<rovsmc.StudyResult " + std::to_string(s.runs.size()) + " runs, " +
               std::to_string(ok) + " ok>";
      },
      py::is_method(study));
}

}  // namespace

}  // namespace rovsmc::python

PYBIND11_MODULE(rovsmc, m) {
  using namespace rovsmc::python;
  m.doc() =
      "rovsmc: output-feedback adaptive terminal sliding-mode control of an underwater vehicle\n"
      "(Wang, Gu, Gao, Zhu), from Python. The same scenarios, numbers and messages as the\n"
      "`rovsmc` command line; runs come back as numpy arrays (docs/python.md).";
  // numpy at import time, not at the first run: the first python3 on PATH is often another
  // interpreter than the one the module was built for, without numpy (docs/python.md).
  try {
    py::module_::import("numpy");
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_ImportError)) throw;
    throw py::import_error("rovsmc needs numpy, which " +
                           py::module_::import("sys").attr("executable").cast<std::string>() +
                           " does not have: use the interpreter it was built for (Debian's "
                           "/usr/bin/python3 with python3-numpy; docs/python.md)");
  }
  define_errors(m);
  define_scenarios(m);
  define_runs(m);
  define_studies(m);
  define_tune(m);
  define_controller(m);
  define_plant(m);
  define_reprs(m);
  m.attr("__version__") = ROVSMC_VERSION;
}
