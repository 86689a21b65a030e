#include "rovsmc/metrics_json.hpp"

#include <cmath>

#include "rovsmc/output_file.hpp"

namespace rovsmc {

namespace {

constexpr const char* kDofNames[kDof] = {"x", "y", "z", "psi"};
constexpr const char* kThrusterNames[kThrusters] = {"u1", "u2", "u3", "u4", "u5"};

class JsonWriter {
 public:
  std::string take() { return std::move(out_); }

  void open(const char* key = nullptr) {
    begin_item(key);
    out_ += '{';
    first_ = true;
    ++depth_;
  }
  void close() {
    --depth_;
    newline();
    out_ += '}';
    first_ = false;
  }
  void number(const char* key, double v) {
    begin_item(key);
    if (std::isfinite(v)) {
      append_double(out_, v);
    } else {
      out_ += "null";
    }
  }
  void string(const char* key, const std::string& v) {
    begin_item(key);
    quoted(v);
  }
  template <class V>
  void per_axis(const char* key, const V& v, const char* const* names) {
    open(key);
    for (int i = 0; i < v.size(); ++i) number(names[i], v[i]);
    close();
  }

 private:
  void newline() {
    out_ += '\n';
    out_.append(static_cast<std::size_t>(2 * depth_), ' ');
  }
  void begin_item(const char* key) {
    if (depth_ > 0) {
      if (!first_) out_ += ',';
      newline();
    }
    first_ = false;
    if (key != nullptr) {
      quoted(key);
      out_ += ": ";
    }
  }
  void quoted(const std::string& s) {
    out_ += '"';
    for (const char c : s) {
      if (c == '"' || c == '\\') {
        out_ += '\\';
        out_ += c;
      } else if (static_cast<unsigned char>(c) < 0x20) {
        static constexpr char kHex[] = "0123456789abcdef";
        out_ += "\\u00";
        out_ += kHex[(c >> 4) & 0xf];
        out_ += kHex[c & 0xf];
      } else {
        out_ += c;
      }
    }
    out_ += '"';
  }

  std::string out_;
  int depth_ = 0;
  bool first_ = true;
};

}  // namespace

std::string metrics_json(const std::vector<RunRecord>& runs, const SimulationSettings& settings,
                         const std::string& scenario_source, std::optional<double> boundary_layer) {
  JsonWriter w;
  w.open();
  w.string("generator", "rovsmc");
  w.string("scenario", scenario_source);
  if (boundary_layer) w.number("boundary_layer", *boundary_layer);
  w.open("settings");
  w.number("duration", settings.duration);
  w.number("step", settings.step);
  w.number("log_interval", settings.log_interval);
  w.number("settling_time", settings.settling_time);
  w.number("convergence_band", settings.convergence_band);
  w.number("observer_convergence_band", settings.observer_convergence_band);
  w.close();
  w.open("controllers");
  for (const RunRecord& run : runs) {
    const SimulationResult& r = run.result;
    const Metrics& m = r.metrics;
    w.open(run.name.c_str());
    w.string("status", r.ok ? "ok" : r.interrupted ? "interrupted" : "diverged");
    w.open("sampling");
    if (run.sampling.sampled()) {
      w.string("mode", "sampled");
      w.number("rate_hz", run.sampling.rate_hz);
      w.number("substeps", run.sampling.resolved_substeps(settings.step));
      w.string("integrator", name(run.sampling.integrator));
    } else {
      w.string("mode", "continuous");
    }
    w.close();
    if (!r.ok && !r.interrupted) {
      w.open("fault");
      w.number("time", r.fault.time);
      w.string("state", state_name(r.fault.state_index));
      w.number("value", r.fault.value);
      w.close();
    }
    w.number("simulated_time", m.duration);
    w.per_axis("tracking_rms", m.tracking_rms, kDofNames);
    w.per_axis("tracking_max", m.tracking_max, kDofNames);
    w.per_axis("convergence_time", m.convergence_time, kDofNames);
    w.per_axis("observer_convergence_time", m.observer_convergence_time, kDofNames);
    w.per_axis("velocity_estimate_rms", m.velocity_estimate_rms, kDofNames);
    w.per_axis("tau_total_variation", m.tau_total_variation, kDofNames);
    w.per_axis("thrust_total_variation", m.thrust_total_variation, kThrusterNames);
    w.per_axis("command_total_variation", m.command_total_variation, kThrusterNames);
    w.number("control_energy", m.control_energy);
    w.number("saturation_fraction", m.saturation_fraction);
    w.per_axis("final_gain", m.final_gain, kDofNames);
    w.per_axis("final_gamma2", m.final_gamma2, kDofNames);
    w.close();
  }
  w.close();
  w.close();
  std::string text = w.take();
  text += '\n';
  return text;
}

}  // namespace rovsmc
