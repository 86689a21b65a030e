#include "rovsmc/plugin_controller.hpp"

#include <dlfcn.h>

#include <cmath>
#include <cstring>
#include <system_error>
#include <utility>

#include "number_text.hpp"
#include "rovsmc/heading.hpp"
#include "rovsmc/vehicle.hpp"

namespace rovsmc {
namespace {

// "plugin PATH: " + what, the start of every load error.
[[noreturn]] void fail(const std::filesystem::path& library, const std::string& what) {
  throw PluginError("plugin " + library.string() + ": " + what);
}

// dlerror()'s text, or `fallback` when it has none.
std::string dl_error_text(const char* fallback) {
  const char* text = dlerror();
  return text != nullptr ? std::string(text) : std::string(fallback);
}

// The symbol `name` of `handle`; throws naming it when the library does not define it.
void* resolve(void* handle, const std::filesystem::path& library, const char* name) {
  dlerror();  // clear a stale error
  void* symbol = dlsym(handle, name);
  if (symbol == nullptr) {
    fail(library, std::string("missing symbol ") + name + " (" +
                      dl_error_text("the symbol is NULL") +
                      "); a plugin defines the five functions of rovsmc/rovsmc_plugin.h");
  }
  return symbol;
}

// A function pointer from dlsym's void* (POSIX guarantees the conversion).
template <class Function>
Function function_cast(void* symbol) {
  Function f;
  static_assert(sizeof f == sizeof symbol);
  std::memcpy(&f, &symbol, sizeof f);
  return f;
}

// Closes a dlopen handle unless released (load's error paths).
struct HandleGuard {
  void* handle;
  ~HandleGuard() {
    if (handle != nullptr) dlclose(handle);
  }
};

void copy(const Vec4& from, double (&to)[4]) {
  for (int i = 0; i < kDof; ++i) to[i] = from[i];
}

}  // namespace

rovsmc_plugin_vehicle plugin_vehicle(const VehicleModel& nominal, int thruster_count) {
  const VehicleParameters& p = nominal.parameters();
  rovsmc_plugin_vehicle v{};
  v.mass = p.mass;
  v.inertia_z = p.inertia_z;
  v.weight = p.weight;
  v.buoyancy = p.buoyancy;
  copy(p.added_mass.vec(), v.added_mass);
  copy(p.linear_damping.vec(), v.linear_damping);
  copy(p.quadratic_damping.vec(), v.quadratic_damping);
  copy(nominal.inertia(), v.inertia);
  copy(nominal.restoring(), v.restoring);
  v.thruster_count = thruster_count;
  return v;
}

const char* plugin_fault_text(PluginFault fault) noexcept {
  switch (fault) {
    case PluginFault::none:
      return "no fault";
    case PluginFault::update_failed:
      return "rovsmc_plugin_update returned an error";
    case PluginFault::non_finite_tau:
      return "tau is not finite";
    case PluginFault::non_finite_thrust:
      return "a thrust command is not finite";
    case PluginFault::bad_thrust_count:
      return "thrust_count is neither 0 nor the vehicle's thruster count";
    case PluginFault::evaluate_failed:
      return "rovsmc_plugin_evaluate returned an error";
  }
  return "unknown fault";
}

PluginController PluginController::load(const std::filesystem::path& library,
                                        const std::vector<PluginParameter>& parameters,
                                        const rovsmc_plugin_vehicle& vehicle, double period,
                                        PluginUpdate update) {
  // Absolute: a name without a slash would make dlopen search LD_LIBRARY_PATH and the system's
  // directories for a library of that name, not load the file the user named.
  std::error_code error;
  std::filesystem::path path = std::filesystem::absolute(library, error);
  if (error) fail(library, "cannot make the path absolute: " + error.message());
  if (!std::isfinite(period) || period <= 0.0) {
    fail(path,
         "the control period " + detail::shortest_text(period) + " s is not positive and finite");
  }
  if (vehicle.thruster_count < 1 || vehicle.thruster_count > ROVSMC_PLUGIN_MAX_THRUSTERS) {
    fail(path, "the vehicle's thruster count " + std::to_string(vehicle.thruster_count) +
                   " is not in 1.." + std::to_string(ROVSMC_PLUGIN_MAX_THRUSTERS));
  }
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status)) {
    fail(path, "no such file" + (error ? " (" + error.message() + ")" : std::string()));
  }
  if (std::filesystem::is_directory(status)) fail(path, "is a directory, not a shared library");

  dlerror();
  HandleGuard guard{dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)};
  if (guard.handle == nullptr) fail(path, "cannot be loaded: " + dl_error_text("dlopen failed"));

  // The version first: no other function is called, and no struct passed, before it matches.
  const auto abi_version = function_cast<rovsmc_plugin_abi_version_fn>(
      resolve(guard.handle, path, "rovsmc_plugin_abi_version"));
  const unsigned version = abi_version();
  if (version != ROVSMC_PLUGIN_ABI_VERSION) {
    fail(path, "ABI version " + std::to_string(version) + ", this rovsmc speaks " +
                   std::to_string(ROVSMC_PLUGIN_ABI_VERSION) +
                   " (rebuild the plugin against this rovsmc's rovsmc/rovsmc_plugin.h)");
  }
  const auto create =
      function_cast<rovsmc_plugin_create_fn>(resolve(guard.handle, path, "rovsmc_plugin_create"));
  PluginController controller;
  controller.reset_ =
      function_cast<rovsmc_plugin_reset_fn>(resolve(guard.handle, path, "rovsmc_plugin_reset"));
  controller.update_ =
      function_cast<rovsmc_plugin_update_fn>(resolve(guard.handle, path, "rovsmc_plugin_update"));
  controller.destroy_ =
      function_cast<rovsmc_plugin_destroy_fn>(resolve(guard.handle, path, "rovsmc_plugin_destroy"));
  // The sixth, optional unless the law is to run continuously.
  dlerror();
  if (void* evaluate = dlsym(guard.handle, "rovsmc_plugin_evaluate"); evaluate != nullptr) {
    controller.evaluate_ = function_cast<rovsmc_plugin_evaluate_fn>(evaluate);
  } else if (update == PluginUpdate::continuous) {
    fail(path, "missing symbol rovsmc_plugin_evaluate (" + dl_error_text("the symbol is NULL") +
                   "); law.update continuous calls it in every RK4 stage: define it, or use "
                   "law.update sampled");
  }

  std::vector<rovsmc_plugin_parameter> c_parameters;
  c_parameters.reserve(parameters.size());
  for (const PluginParameter& parameter : parameters) {
    if (parameter.values.empty()) fail(path, "parameter " + parameter.name + " has no value");
    c_parameters.push_back(
        {parameter.name.c_str(), parameter.values.data(), parameter.values.size()});
  }
  controller.message_ = std::make_unique<char[]>(kPluginMessageSize);
  char* message = controller.message_.get();
  message[0] = '\0';
  void* state = nullptr;
  const int code = create(c_parameters.empty() ? nullptr : c_parameters.data(), c_parameters.size(),
                          &vehicle, period, &state, message, kPluginMessageSize);
  message[kPluginMessageSize - 1] = '\0';  // a plugin that filled the buffer without a NUL
  if (code != 0) {
    fail(path, "rovsmc_plugin_create failed (code " + std::to_string(code) + ")" +
                   (message[0] != '\0' ? std::string(": ") + message : std::string()));
  }
  controller.library_ = std::move(path);
  controller.handle_ = std::exchange(guard.handle, nullptr);
  controller.state_ = state;
  controller.period_ = period;
  controller.thruster_count_ = vehicle.thruster_count;
  return controller;
}

PluginController::PluginController(PluginController&& other) noexcept
    : library_(std::move(other.library_)),
      handle_(std::exchange(other.handle_, nullptr)),
      state_(std::exchange(other.state_, nullptr)),
      reset_(std::exchange(other.reset_, nullptr)),
      update_(std::exchange(other.update_, nullptr)),
      destroy_(std::exchange(other.destroy_, nullptr)),
      evaluate_(std::exchange(other.evaluate_, nullptr)),
      period_(other.period_),
      thruster_count_(other.thruster_count_),
      message_(std::move(other.message_)) {}

PluginController& PluginController::operator=(PluginController&& other) noexcept {
  if (this != &other) {
    release();
    library_ = std::move(other.library_);
    handle_ = std::exchange(other.handle_, nullptr);
    state_ = std::exchange(other.state_, nullptr);
    reset_ = std::exchange(other.reset_, nullptr);
    update_ = std::exchange(other.update_, nullptr);
    destroy_ = std::exchange(other.destroy_, nullptr);
    evaluate_ = std::exchange(other.evaluate_, nullptr);
    period_ = other.period_;
    thruster_count_ = other.thruster_count_;
    message_ = std::move(other.message_);
  }
  return *this;
}

PluginController::~PluginController() {
  release();
}

void PluginController::release() noexcept {
  if (handle_ == nullptr) return;  // moved from
  destroy_(state_);
  dlclose(handle_);
  handle_ = nullptr;
  state_ = nullptr;
}

void PluginController::reset() noexcept {
  reset_(state_);
}

PluginResult PluginController::update(double t, const Vec4& eta,
                                      const SignalSample& reference) noexcept {
  ExternalLawInputs in;
  in.t = t;
  in.eta = eta;
  const CosSin j = heading_cos_sin(eta[3]);
  in.cos_psi = j.cos;
  in.sin_psi = j.sin;
  in.eta_hat = eta;
  in.reference = reference;
  return step(in);
}

rovsmc_plugin_inputs PluginController::c_inputs(const ExternalLawInputs& in) const noexcept {
  rovsmc_plugin_inputs inputs{};
  inputs.t = in.t;
  inputs.period = period_;
  copy(in.eta, inputs.eta);
  inputs.cos_psi = in.cos_psi;
  inputs.sin_psi = in.sin_psi;
  copy(in.eta_hat, inputs.eta_hat);
  copy(in.nu_hat, inputs.nu_hat);
  copy(in.reference.value, inputs.eta_d);
  copy(in.reference.rate, inputs.eta_d_dot);
  copy(in.reference.acceleration, inputs.eta_d_ddot);
  return inputs;
}

PluginResult PluginController::step(const ExternalLawInputs& in) noexcept {
  const rovsmc_plugin_inputs inputs = c_inputs(in);
  rovsmc_plugin_outputs outputs{};
  char* message = message_.get();
  message[0] = '\0';
  const int code = update_(state_, &inputs, &outputs, message, kPluginMessageSize);
  return checked(code, outputs, PluginFault::update_failed);
}

PluginResult PluginController::evaluate(const ExternalLawInputs& in) const noexcept {
  if (evaluate_ == nullptr) return ExternalLaw::evaluate(in);
  const rovsmc_plugin_inputs inputs = c_inputs(in);
  rovsmc_plugin_outputs outputs{};
  char* message = message_.get();
  message[0] = '\0';
  const int code = evaluate_(state_, &inputs, &outputs, message, kPluginMessageSize);
  return checked(code, outputs, PluginFault::evaluate_failed);
}

PluginResult PluginController::checked(int code, const rovsmc_plugin_outputs& outputs,
                                       PluginFault failed) const noexcept {
  char* message = message_.get();
  message[kPluginMessageSize - 1] = '\0';
  PluginResult result;
  result.code = code;
  const auto fault = [&result](PluginFault why) {
    result.ok = false;
    result.fault = why;
    result.tau.setZero();
    result.thrust_count = 0;
    result.thrust.setZero();
    return result;
  };
  if (code != 0) {
    result.message = message;
    return fault(failed);
  }
  for (int i = 0; i < kDof; ++i) result.tau[i] = outputs.tau[i];
  if (outputs.thrust_count == 0) {
    if (!result.tau.allFinite()) return fault(PluginFault::non_finite_tau);
    return result;
  }
  if (outputs.thrust_count != thruster_count_) return fault(PluginFault::bad_thrust_count);
  result.tau.setZero();  // ignored when the plugin commands the thrusters
  result.thrust_count = outputs.thrust_count;
  for (int i = 0; i < outputs.thrust_count; ++i) result.thrust[i] = outputs.thrust[i];
  if (!result.thrust.allFinite()) return fault(PluginFault::non_finite_thrust);
  return result;
}

bool plugin_allowed(const std::filesystem::path& library,
                    std::span<const std::filesystem::path> allowed) {
  std::error_code error;
  const std::filesystem::path wanted = std::filesystem::weakly_canonical(library, error);
  if (error || wanted.empty()) return false;
  for (const std::filesystem::path& candidate : allowed) {
    const std::filesystem::path allowed_path = std::filesystem::weakly_canonical(candidate, error);
    if (!error && allowed_path == wanted) return true;
  }
  return false;
}

std::string plugin_refusal_message(std::string_view where, const std::filesystem::path& library) {
  std::error_code error;
  std::filesystem::path shown = std::filesystem::weakly_canonical(library, error);
  if (error || shown.empty()) shown = library;
  std::string out(where);
  if (!out.empty()) out += ": ";
  out += "refusing to load the plugin " + library.string() +
         ": loading a plugin runs its code, and a scenario or study file may come from someone "
         "else; if you trust this library, allow it with --allow-plugin " +
         shown.string();
  return out;
}

}  // namespace rovsmc
