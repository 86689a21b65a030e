// The C interface (rovsmc_c.h) over SampledController. Every entry point catches
// everything: no exception crosses into C.
#include "rovsmc/rovsmc_c.h"

#include <cmath>
#include <cstring>
#include <exception>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>

#include <vector>

#include "number_text.hpp"
#include "rovsmc/kernel_from_scenario.hpp"
#include "rovsmc/sampled_controller.hpp"
#include "scenario_fields.hpp"

static_assert(ROVSMC_MAX_THRUSTERS == rovsmc::kMaxThrusters);
static_assert(ROVSMC_INPUT_LIMIT == rovsmc::kKernelInputLimit);
static_assert(ROVSMC_FLAG_TIME_INVALID == static_cast<unsigned>(rovsmc::UpdateFlag::time_invalid));
static_assert(ROVSMC_FLAG_MEASUREMENT_REJECTED ==
              static_cast<unsigned>(rovsmc::UpdateFlag::measurement_rejected));
static_assert(ROVSMC_FLAG_REFERENCE_HELD ==
              static_cast<unsigned>(rovsmc::UpdateFlag::reference_held));
static_assert(ROVSMC_FLAG_STATE_RESET == static_cast<unsigned>(rovsmc::UpdateFlag::state_reset));
static_assert(ROVSMC_FLAG_COMMAND_REPLACED ==
              static_cast<unsigned>(rovsmc::UpdateFlag::command_replaced));

struct rovsmc_controller {
  rovsmc::SampledController kernel;
  std::vector<std::string> thruster_names;  // resolved_layout()'s, for the C caller
};

namespace {

void write_message(char* message, size_t size, const std::string& text) {
  if (message == nullptr || size == 0) return;
  const size_t n = text.size() < size - 1 ? text.size() : size - 1;
  std::memcpy(message, text.data(), n);
  message[n] = '\0';
}

rovsmc::Vec4 vec4(const double* v) {
  return rovsmc::Vec4(v[0], v[1], v[2], v[3]);
}

void copy(const rovsmc::Vec4& v, double* out) {
  for (int i = 0; i < rovsmc::kDof; ++i) out[i] = v[i];
}

// The C++ parameters a C configuration stands for.
rovsmc::SampledControllerParameters kernel_parameters_from_c(const rovsmc_controller_config& c) {
  using namespace rovsmc;
  const std::string name = c.preset == nullptr ? "" : c.preset;
  const std::optional<ControllerParameters> p = preset(name);
  if (!p) {
    throw std::invalid_argument("rovsmc_controller_config.preset: '" + name +
                                "' is not a preset; allowed: " + listed_names(kPresetNames));
  }
  // The scenario's rule for nominal_scale (scenario_fields.hpp); the kernel checks the rest.
  const detail::Field& scale = detail::kNominalScale;
  if (!std::isfinite(c.nominal_scale) || !scale.rule.accepts(c.nominal_scale)) {
    throw std::invalid_argument(
        "rovsmc_controller_config.nominal_scale: " + detail::shortest_text(c.nominal_scale) +
        " is out of range; allowed: " + detail::allowed_text(scale.rule, scale.key));
  }
  const std::optional<Integrator> integrator =
      c.integrator == nullptr ? std::nullopt : integrator_named(c.integrator);
  if (!integrator) {
    throw std::invalid_argument(
        "rovsmc_controller_config.integrator: " +
        (c.integrator == nullptr ? std::string("NULL") : "'" + std::string(c.integrator) + "'") +
        " is not an integrator; allowed: " + listed_names(kIntegrators));
  }
  SampledControllerParameters k;
  k.nominal_vehicle = scaled(VehicleParameters{}, c.nominal_scale);
  k.thrusters.saturate = c.saturate != 0;
  k.controller = *p;
  k.controller.law.boundary_layer.setConstant(c.boundary_layer);
  k.period = c.period;
  k.substeps = c.substeps;
  k.integrator = *integrator;
  return k;
}

// Builds the parameters with `make` and the handle from them; every failure becomes a status
// and a message, *out NULL.
template <class Make>
int create(rovsmc_controller** out, char* message, size_t message_size, Make&& make) {
  write_message(message, message_size, "");
  if (out == nullptr) {
    write_message(message, message_size, "out must not be NULL");
    return ROVSMC_NULL_POINTER;
  }
  *out = nullptr;
  try {
    const rovsmc::SampledControllerParameters p = make();
    std::vector<std::string> names;
    for (const rovsmc::ThrusterSpec& t : rovsmc::resolved_layout(p.thrusters)) {
      names.push_back(t.name);
    }
    rovsmc_controller* c =
        new (std::nothrow) rovsmc_controller{rovsmc::SampledController(p), std::move(names)};
    if (c == nullptr) {
      write_message(message, message_size, "out of memory");
      return ROVSMC_OUT_OF_MEMORY;
    }
    *out = c;
    return ROVSMC_OK;
  } catch (const std::invalid_argument& e) {
    write_message(message, message_size, e.what());
    return ROVSMC_INVALID_ARGUMENT;
  } catch (const rovsmc::ScenarioError& e) {
    write_message(message, message_size, e.what());
    return ROVSMC_INVALID_ARGUMENT;
  } catch (const std::bad_alloc&) {
    write_message(message, message_size, "out of memory");
    return ROVSMC_OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    write_message(message, message_size, e.what());
    return ROVSMC_INTERNAL_ERROR;
  } catch (...) {
    write_message(message, message_size, "unknown error");
    return ROVSMC_INTERNAL_ERROR;
  }
}

// The fields every result type has, from the kernel's result.
template <class Result>
void copy_result(const rovsmc::SampledControllerResult& r, int count, Result& out) {
  out.time = r.time;
  constexpr int room = static_cast<int>(sizeof out.command / sizeof out.command[0]);
  for (int i = 0; i < room; ++i) out.command[i] = i < count ? r.command[i] : 0.0;
  copy(r.tau, out.tau);
  copy(r.eta_hat, out.eta_hat);
  copy(r.nu_hat, out.nu_hat);
  copy(r.sliding_variable, out.sliding_variable);
  copy(r.switching_gain, out.switching_gain);
  copy(r.gamma2, out.gamma2);
  out.flags = r.status.flags;
}

}  // namespace

extern "C" {

void rovsmc_controller_config_init(rovsmc_controller_config* config) {
  if (config == nullptr) return;
  const rovsmc::SampledControllerParameters defaults;
  config->preset = rovsmc::name(rovsmc::PresetId::antsmc);  // rovsmc_c.h: the default
  config->period = defaults.period;
  config->substeps = defaults.substeps;
  config->integrator = rovsmc::name(defaults.integrator);
  config->nominal_scale = 0.8;
  config->boundary_layer = 0.0;
  config->saturate = 1;
}

int rovsmc_controller_create(const rovsmc_controller_config* config, rovsmc_controller** out,
                             char* message, size_t message_size) {
  if (config == nullptr) {
    write_message(message, message_size, "config and out must not be NULL");
    if (out != nullptr) *out = nullptr;
    return ROVSMC_NULL_POINTER;
  }
  return create(out, message, message_size, [&] { return kernel_parameters_from_c(*config); });
}

int rovsmc_controller_create_from_scenario(const char* yaml, const char* controller,
                                           rovsmc_controller** out, char* message,
                                           size_t message_size) {
  if (controller == nullptr) {
    write_message(message, message_size, "controller and out must not be NULL");
    if (out != nullptr) *out = nullptr;
    return ROVSMC_NULL_POINTER;
  }
  return create(out, message, message_size, [&] {
    const rovsmc::Scenario s = yaml == nullptr ? rovsmc::default_scenario()
                                               : rovsmc::parse_scenario(yaml, "(scenario text)");
    return rovsmc::kernel_from_scenario(s, controller);
  });
}

int rovsmc_controller_create_from_scenario_file(const char* path, const char* controller,
                                                rovsmc_controller** out, char* message,
                                                size_t message_size) {
  if (path == nullptr || controller == nullptr) {
    write_message(message, message_size, "path, controller and out must not be NULL");
    if (out != nullptr) *out = nullptr;
    return ROVSMC_NULL_POINTER;
  }
  return create(out, message, message_size, [&] {
    return rovsmc::kernel_from_scenario(rovsmc::load_scenario(path), controller);
  });
}

int rovsmc_controller_thruster_count(const rovsmc_controller* controller) {
  return controller == nullptr ? 0 : controller->kernel.law().thrusters().count();
}

const char* rovsmc_controller_thruster_name(const rovsmc_controller* controller, int i) {
  if (controller == nullptr || i < 0 || i >= static_cast<int>(controller->thruster_names.size())) {
    return nullptr;
  }
  return controller->thruster_names[static_cast<std::size_t>(i)].c_str();
}

void rovsmc_controller_destroy(rovsmc_controller* controller) {
  delete controller;
}

int rovsmc_controller_reset(rovsmc_controller* controller, const double eta_hat0[4],
                            const double nu_hat0[4]) {
  if (controller == nullptr || eta_hat0 == nullptr || nu_hat0 == nullptr) {
    return ROVSMC_NULL_POINTER;
  }
  controller->kernel.reset(vec4(eta_hat0), vec4(nu_hat0));
  return ROVSMC_OK;
}

int rovsmc_controller_update(rovsmc_controller* controller, double t, const double measured_eta[4],
                             const double eta_d[4], const double eta_d_dot[4],
                             const double eta_d_ddot[4], rovsmc_controller_result* result) {
  if (controller == nullptr || measured_eta == nullptr || eta_d == nullptr ||
      eta_d_dot == nullptr || eta_d_ddot == nullptr || result == nullptr) {
    return ROVSMC_NULL_POINTER;
  }
  const int count = controller->kernel.law().thrusters().count();
  if (count > 5) return ROVSMC_INVALID_ARGUMENT;  // no room: rovsmc_controller_update_n
  const rovsmc::SampledControllerResult& r = controller->kernel.update(
      t, vec4(measured_eta), vec4(eta_d), vec4(eta_d_dot), vec4(eta_d_ddot));
  copy_result(r, count, *result);
  return ROVSMC_OK;
}

int rovsmc_controller_update_n(rovsmc_controller* controller, double t,
                               const double measured_eta[4], const double eta_d[4],
                               const double eta_d_dot[4], const double eta_d_ddot[4],
                               rovsmc_controller_result_n* result) {
  if (controller == nullptr || measured_eta == nullptr || eta_d == nullptr ||
      eta_d_dot == nullptr || eta_d_ddot == nullptr || result == nullptr) {
    return ROVSMC_NULL_POINTER;
  }
  const int count = controller->kernel.law().thrusters().count();
  const rovsmc::SampledControllerResult& r = controller->kernel.update(
      t, vec4(measured_eta), vec4(eta_d), vec4(eta_d_dot), vec4(eta_d_ddot));
  result->thrusters = count;
  copy_result(r, count, *result);
  return ROVSMC_OK;
}

const char* rovsmc_status_string(int status) {
  switch (status) {
    case ROVSMC_OK:
      return "ok";
    case ROVSMC_INVALID_ARGUMENT:
      return "invalid argument";
    case ROVSMC_NULL_POINTER:
      return "null pointer";
    case ROVSMC_OUT_OF_MEMORY:
      return "out of memory";
    case ROVSMC_INTERNAL_ERROR:
      return "internal error";
    default:
      return "unknown status";
  }
}

const char* rovsmc_flag_string(unsigned int flag) {
  for (const rovsmc::UpdateFlag f : rovsmc::kUpdateFlags) {
    if (flag == static_cast<unsigned>(f)) return rovsmc::name(f);
  }
  return nullptr;
}

int rovsmc_c_api_version(void) {
  return ROVSMC_C_API_VERSION;
}

}  // extern "C"
