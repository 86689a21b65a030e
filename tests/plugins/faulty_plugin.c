/* A plugin that goes wrong on purpose, for tests/test_plugin_controller.cpp. Parameters:
 *   nan_after: N   updates N+1, N+2, ... return tau_x = NaN           (default: never)
 *   fail_after: N  updates N+1, ... return 7 with the message "failed at update K"
 *   thrust_count: N  return N thrust commands (each 1.5 N) instead of tau (default 0)
 *   nan_thrust: 1  with thrust_count, the last command is +inf
 *   echo: 1  tau = (period, the vehicle's thruster_count, its restoring g_z, t): what create
 *            and update were given
 *   echo_estimates: 1  tau = (eta_hat x, nu_hat r, cos_psi, sin_psi): the ABI-2 inputs
 * Otherwise tau = (1, 2, 3, 4) times the update's number (1, 2, ...) since create or reset.
 * rovsmc_plugin_evaluate (law.update continuous), pure:
 *   fault_time: T  from t >= T return 7 with the message "failed at t = ..."   (default never)
 *   nan_time: T    from t >= T tau_x = NaN                                     (default never)
 *   otherwise tau = 0, or with echo_estimates as update. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rovsmc/rovsmc_plugin.h"

typedef struct faulty_state {
  long nan_after;
  long fail_after;
  int thrust_count;
  int nan_thrust;
  int echo;
  int echo_estimates;
  double fault_time;
  double nan_time;
  double period;
  int vehicle_thrusters;
  double restoring_z;
  long updates; /* since create or reset */
} faulty_state;

ROVSMC_PLUGIN_EXPORT unsigned rovsmc_plugin_abi_version(void) {
  return ROVSMC_PLUGIN_ABI_VERSION;
}

ROVSMC_PLUGIN_EXPORT int rovsmc_plugin_create(const rovsmc_plugin_parameter* parameters,
                                              size_t parameter_count,
                                              const rovsmc_plugin_vehicle* vehicle, double period,
                                              void** state, char* message, size_t message_size) {
  faulty_state* s = (faulty_state*)calloc(1, sizeof *s);
  size_t i;
  if (s == NULL) return 1;
  s->nan_after = -1;
  s->fail_after = -1;
  s->fault_time = INFINITY;
  s->nan_time = INFINITY;
  s->period = period;
  s->vehicle_thrusters = vehicle->thruster_count;
  s->restoring_z = vehicle->restoring[2];
  for (i = 0; i < parameter_count; ++i) {
    const char* name = parameters[i].name;
    const double value = parameters[i].values[0];
    if (strcmp(name, "nan_after") == 0) {
      s->nan_after = (long)value;
    } else if (strcmp(name, "fail_after") == 0) {
      s->fail_after = (long)value;
    } else if (strcmp(name, "thrust_count") == 0) {
      s->thrust_count = (int)value;
    } else if (strcmp(name, "nan_thrust") == 0) {
      s->nan_thrust = value != 0.0;
    } else if (strcmp(name, "echo") == 0) {
      s->echo = value != 0.0;
    } else if (strcmp(name, "echo_estimates") == 0) {
      s->echo_estimates = value != 0.0;
    } else if (strcmp(name, "fault_time") == 0) {
      s->fault_time = value;
    } else if (strcmp(name, "nan_time") == 0) {
      s->nan_time = value;
    } else {
      snprintf(message, message_size, "unknown parameter %s", name);
      free(s);
      return 3;
    }
  }
  *state = s;
  return 0;
}

ROVSMC_PLUGIN_EXPORT void rovsmc_plugin_reset(void* state) {
  ((faulty_state*)state)->updates = 0;
}

/* tau = (eta_hat x, nu_hat r, cos_psi, sin_psi): the ABI-2 inputs, for echo_estimates. */
static void echo_estimates(const rovsmc_plugin_inputs* in, rovsmc_plugin_outputs* out) {
  out->tau[0] = in->eta_hat[0];
  out->tau[1] = in->nu_hat[3];
  out->tau[2] = in->cos_psi;
  out->tau[3] = in->sin_psi;
}

ROVSMC_PLUGIN_EXPORT int rovsmc_plugin_update(void* state, const rovsmc_plugin_inputs* in,
                                              rovsmc_plugin_outputs* out, char* message,
                                              size_t message_size) {
  faulty_state* s = (faulty_state*)state;
  const double k = (double)++s->updates;
  int i;
  if (s->fail_after >= 0 && s->updates > s->fail_after) {
    snprintf(message, message_size, "failed at update %ld", s->updates);
    return 7;
  }
  if (s->echo_estimates) {
    echo_estimates(in, out);
    return 0;
  }
  if (s->echo) {
    out->tau[0] = s->period;
    out->tau[1] = (double)s->vehicle_thrusters;
    out->tau[2] = s->restoring_z;
    out->tau[3] = in->t;
    return 0;
  }
  for (i = 0; i < 4; ++i) out->tau[i] = (i + 1) * k;
  if (s->nan_after >= 0 && s->updates > s->nan_after) out->tau[0] = nan("");
  if (s->thrust_count > 0) {
    out->thrust_count = s->thrust_count;
    for (i = 0; i < s->thrust_count && i < ROVSMC_PLUGIN_MAX_THRUSTERS; ++i) out->thrust[i] = 1.5;
    if (s->nan_thrust) out->thrust[s->thrust_count - 1] = INFINITY;
  }
  return 0;
}

ROVSMC_PLUGIN_EXPORT int rovsmc_plugin_evaluate(const void* state, const rovsmc_plugin_inputs* in,
                                                rovsmc_plugin_outputs* out, char* message,
                                                size_t message_size) {
  const faulty_state* s = (const faulty_state*)state;
  if (in->t >= s->fault_time) {
    snprintf(message, message_size, "failed at t = %g", in->t);
    return 7;
  }
  if (s->echo_estimates) echo_estimates(in, out);
  if (in->t >= s->nan_time) out->tau[0] = nan("");
  return 0;
}

ROVSMC_PLUGIN_EXPORT void rovsmc_plugin_destroy(void* state) {
  free(state);
}
