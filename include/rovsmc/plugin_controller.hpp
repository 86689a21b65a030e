// A user's controller from a shared library (the C interface rovsmc/rovsmc_plugin.h; docs/
// plugins.md): loaded with dlopen, its ABI version checked, created with its parameters and the
// nominal vehicle, updated once per control period (rovsmc_plugin_update), or evaluated in every
// RK4 stage (rovsmc_plugin_evaluate, law.update continuous).
//
// Loading a library runs its code (its constructors run inside dlopen), and scenario and study
// files travel between people: a host loads a library named in a file only when the command line
// allows that file (`--allow-plugin PATH`). plugin_allowed() is that rule and
// plugin_refusal_message() the refusal, so that every entry point refuses in the same words.
//
// load() validates and throws PluginError naming the library and the problem. update() is the
// real-time step: it calls the plugin and checks what came back, allocates nothing and throws
// nothing; a failed update or a non-finite output comes back as ok = false with the fault, a
// numerical fault for the caller to report.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rovsmc/names.hpp"
#include "rovsmc/rovsmc_plugin.h"
#include "rovsmc/signals.hpp"
#include "rovsmc/types.hpp"

namespace rovsmc {

class VehicleModel;

/// A plugin that cannot be loaded or created. The message names the library's path and what is
/// wrong, e.g. `plugin /x/pd.so: missing symbol rovsmc_plugin_update (...)`.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One parameter passed to the plugin's create: a name and its values (a scalar is one value).
struct PluginParameter {
  std::string name;
  std::vector<double> values;
};

/// How a plugin law runs (controllers.NAME.law.update; docs/plugins.md).
enum class PluginUpdate : unsigned char {
  sampled,     ///< rovsmc_plugin_update once per control period, its command held (the default)
  continuous,  ///< rovsmc_plugin_evaluate in every RK4 stage, as the paper's law runs
};
inline constexpr std::array<Named<PluginUpdate>, 2> kPluginUpdates{{
    {"sampled", PluginUpdate::sampled},
    {"continuous", PluginUpdate::continuous},
}};
// The table of the enum's names, found by argument-dependent lookup (the archives' choice()).
constexpr const auto& names_table(PluginUpdate) {
  return kPluginUpdates;
}

/// A scenario's plugin law (law.type plugin): the library and its parameters
/// (controllers.NAME.plugin, controllers.NAME.parameters; docs/plugins.md).
struct PluginLawParameters {
  std::string library;  ///< the shared library's path (the reader makes it absolute)
  std::vector<PluginParameter> parameters;
  PluginUpdate update = PluginUpdate::sampled;  ///< law.update
};

/// The vehicle as a plugin sees it (rovsmc_plugin_vehicle): `nominal`'s parameters, M's
/// diagonal and g, and the layout's thruster count (1..kMaxThrusters).
rovsmc_plugin_vehicle plugin_vehicle(const VehicleModel& nominal, int thruster_count);

/// What was wrong with an update.
enum class PluginFault : std::uint8_t {
  none,
  update_failed,      ///< rovsmc_plugin_update returned nonzero
  non_finite_tau,     ///< a component of tau is NaN or infinite
  non_finite_thrust,  ///< a thrust command is NaN or infinite
  bad_thrust_count,   ///< thrust_count neither 0 nor the vehicle's thruster count
  evaluate_failed,    ///< rovsmc_plugin_evaluate returned nonzero (or the law has none)
};
/// A fault in words, e.g. "tau is not finite" (never null).
const char* plugin_fault_text(PluginFault fault) noexcept;

/// The result of one update. When ok, either thrust_count is 0 and tau is the body force to
/// allocate, or thrust_count is the vehicle's thruster count and thrust[0 .. thrust_count - 1]
/// are the thrusters' commands [N]. When not ok, tau and thrust are zero and `fault` says why.
struct PluginResult {
  bool ok = true;
  PluginFault fault = PluginFault::none;
  int code = 0;  ///< the plugin's return code (nonzero: update_failed)
  /// (X, Y, Z [N], N [N m]), body frame.
  Vec4 tau = Vec4::Zero();
  int thrust_count = 0;
  ThrustVector thrust = ThrustVector::Zero();
  /// update_failed: the plugin's message ("" if it wrote none); otherwise "". Valid until the
  /// next update or the controller's destruction (a buffer the controller owns).
  const char* message = "";
};

/// What an external law sees at one instant (rovsmc_plugin_inputs without the period).
struct ExternalLawInputs {
  double t = 0.0;               ///< [s]
  Vec4 eta = Vec4::Zero();      ///< the measured position (earth NED [m, rad])
  double cos_psi = 1.0;         ///< cos eta[3], heading_cos_sin (as the library's own law)
  double sin_psi = 0.0;         ///< sin eta[3]
  Vec4 eta_hat = Vec4::Zero();  ///< the estimator's position (earth NED [m, rad])
  Vec4 nu_hat = Vec4::Zero();   ///< its body velocity [m/s, rad/s]
  SignalSample reference{Vec4::Zero(), Vec4::Zero(), Vec4::Zero()};
};

/// A law outside the library, run by a composition (composition_controller.hpp) once per update:
/// a plugin's library (PluginController) or a caller's own (a Python callable,
/// rovsmc.simulate(controller=...)). t, the measured position (and the estimates) and the
/// reference in; tau or thrust commands out, or a fault. No function throws.
class ExternalLaw {
 public:
  virtual ~ExternalLaw() = default;
  virtual void reset() noexcept = 0;
  virtual PluginResult update(double t, const Vec4& eta,
                              const SignalSample& reference) noexcept = 0;
  /// One control period with the estimates too; by default update(t, eta, reference).
  virtual PluginResult step(const ExternalLawInputs& in) noexcept {
    return update(in.t, in.eta, in.reference);
  }
  /// Whether evaluate() is the law's (law.update continuous): by default not.
  virtual bool continuous() const noexcept { return false; }
  /// The law at one RK4 stage, without changing its state; by default the fault
  /// evaluate_failed.
  virtual PluginResult evaluate(const ExternalLawInputs&) const noexcept {
    PluginResult r;
    r.ok = false;
    r.fault = PluginFault::evaluate_failed;
    return r;
  }
};

/// A loaded plugin and one instance of its controller. Movable, not copyable; destroys the
/// instance and closes the library when it goes.
class PluginController final : public ExternalLaw {
 public:
  /// dlopen `library` (RTLD_NOW | RTLD_LOCAL, as an absolute path, so no library search path
  /// is consulted), resolve the five functions (and rovsmc_plugin_evaluate if it has it), check
  /// the ABI version, and create an instance with `parameters`, `vehicle` and the control
  /// period [s] (> 0). Throws PluginError naming the library: no such file, dlopen's own error,
  /// a missing symbol (rovsmc_plugin_evaluate when `update` is continuous), the wrong ABI
  /// version, a period that is not positive and finite, or create's failure with the plugin's
  /// message.
  static PluginController load(const std::filesystem::path& library,
                               const std::vector<PluginParameter>& parameters,
                               const rovsmc_plugin_vehicle& vehicle, double period,
                               PluginUpdate update = PluginUpdate::sampled);

  PluginController(PluginController&& other) noexcept;
  PluginController& operator=(PluginController&& other) noexcept;
  PluginController(const PluginController&) = delete;
  PluginController& operator=(const PluginController&) = delete;
  ~PluginController();

  /// The instance as after load (rovsmc_plugin_reset).
  void reset() noexcept override;

  /// One control period at time t [s]: the measured position eta (earth NED [m, rad]) and the
  /// reference with its two derivatives, without estimates (eta_hat = eta, nu_hat = 0). No
  /// allocation, no exception, no I/O.
  PluginResult update(double t, const Vec4& eta, const SignalSample& reference) noexcept override;
  /// The same with every input (rovsmc_plugin_update).
  PluginResult step(const ExternalLawInputs& in) noexcept override;
  /// Whether the library has rovsmc_plugin_evaluate.
  bool continuous() const noexcept override { return evaluate_ != nullptr; }
  /// rovsmc_plugin_evaluate at one instant (the plugin's state unchanged); without the function
  /// the fault evaluate_failed. No allocation, no exception, no I/O.
  PluginResult evaluate(const ExternalLawInputs& in) const noexcept override;

  /// The library as given to load, made absolute.
  const std::filesystem::path& library() const { return library_; }
  double period() const { return period_; }

 private:
  PluginController() = default;
  void release() noexcept;
  // The inputs of `in` and this instance's period.
  rovsmc_plugin_inputs c_inputs(const ExternalLawInputs& in) const noexcept;
  // The result of a call that returned `code` with `outputs`; `failed` its fault when nonzero.
  PluginResult checked(int code, const rovsmc_plugin_outputs& outputs,
                       PluginFault failed) const noexcept;

  std::filesystem::path library_;
  void* handle_ = nullptr;  // dlopen's
  void* state_ = nullptr;   // create's
  rovsmc_plugin_reset_fn reset_ = nullptr;
  rovsmc_plugin_update_fn update_ = nullptr;
  rovsmc_plugin_destroy_fn destroy_ = nullptr;
  rovsmc_plugin_evaluate_fn evaluate_ = nullptr;  // optional
  double period_ = 0.0;
  int thruster_count_ = 0;
  std::unique_ptr<char[]> message_;  // update's message buffer, kPluginMessageSize bytes
};

/// The size of the message buffer create and update may write (with the NUL).
inline constexpr std::size_t kPluginMessageSize = 512;

/// Whether `library` is one of `allowed` (the `--allow-plugin` paths): the same file by
/// canonical path (std::filesystem::weakly_canonical, relative paths taken from the current
/// directory), so a different relative spelling or a symlink to an allowed file is allowed and
/// nothing else is. A path that cannot be resolved is not allowed.
bool plugin_allowed(const std::filesystem::path& library,
                    std::span<const std::filesystem::path> allowed);

/// The refusal of a library a file names but the command line did not allow: `where` (e.g.
/// "study.yaml:4:11: controllers.mine.plugin") and how to allow it, e.g.
/// `where: refusing to load the plugin lib/pd.so: loading a plugin runs its code, and this
/// file may come from someone else; if you trust it, pass --allow-plugin lib/pd.so`.
std::string plugin_refusal_message(std::string_view where, const std::filesystem::path& library);

}  // namespace rovsmc
