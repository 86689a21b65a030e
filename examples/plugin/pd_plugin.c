/* A controller plugin (rovsmc/rovsmc_plugin.h, docs/plugins.md): PD on the measured position
 * with gravity (net buoyancy) compensation, in the body frame at the measured heading.
 *
 *   e        = eta_d - eta, its heading component wrapped to [-pi, pi]        (earth NED)
 *   v_k      = (eta_k - eta_{k-1}) / T, the heading difference wrapped        (raw rate)
 *   eta_dot  += a (v_k - eta_dot),  a = T / (T + T_f)        (first-order filter, T_f >= 0)
 *   f        = Kp e + Kd (eta_d_dot - eta_dot)                                (earth frame)
 *   tau      = J(psi)^T f + g                                                  (body frame)
 *
 * with T the control period, psi the measured heading and g = (0, 0, W_B - W, 0) the nominal
 * restoring vector, which sits on the left of M nu_dot + C nu + D nu + g = tau: adding it
 * cancels the net buoyancy (holding depth on a buoyant vehicle needs tau_z = +g_z). At the
 * first update after create or reset the rate estimate is zero (no previous sample). (ABI 2 also
 * passes the estimator's eta_hat and nu_hat; this PD differentiates the measurement itself, and
 * examples/plugin/smc_plugin.c is a law on the estimates.)
 *
 * Parameters (controllers.NAME.parameters), each optional:
 *   kp: [x, y, z, psi]   N/m, N/m, N/m, N m/rad        default [20, 20, 20, 5]
 *   kd: [x, y, z, psi]   N s/m, N s/m, N s/m, N m s/rad default [10, 10, 10, 2]
 *   (kp and kd: four values, or one for all four DOF)
 *   velocity_filter_time_constant: T_f [s] >= 0        default 0.05 (0: no filter)
 * The defaults are of the order POLARIS needs (M about 8-11 kg, 2.7 kg m^2), not tuned.
 * Gains must be finite and >= 0; an unknown name or a wrong count fails create.
 *
 * Build:  cc -std=c99 -O2 -fPIC -shared -I include examples/plugin/pd_plugin.c -o pd_plugin.so -lm
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rovsmc/rovsmc_plugin.h"

static const double kPi = 3.14159265358979323846;

typedef struct pd_state {
  double kp[4];
  double kd[4];
  double filter_time_constant; /* T_f [s] */
  double period;               /* T [s] */
  double restoring[4];         /* g [N, N, N, N m] */
  int have_previous;           /* 0 until the first update after create/reset */
  double previous_eta[4];
  double eta_dot[4]; /* the filtered rate estimate [m/s, rad/s] */
} pd_state;

/* The angle in [-pi, pi]. */
static double wrap_pi(double angle) {
  return remainder(angle, 2.0 * kPi);
}

static int fail(char* message, size_t message_size, const char* text, const char* name) {
  if (message != NULL && message_size > 0) snprintf(message, message_size, text, name);
  return 1;
}

/* Copies `count` values of parameter p into out (want values, each finite and >= 0). */
static int read_gains(const rovsmc_plugin_parameter* p, double* out, size_t want, char* message,
                      size_t message_size) {
  size_t i;
  /* One value for all DOF, as a scenario's per-DOF keys take it, or `want` values. */
  if (want == 1 && p->count != 1)
    return fail(message, message_size, "%s: wants one value", p->name);
  if (p->count != want && p->count != 1) {
    return fail(message, message_size, "%s: wants one value or four [x, y, z, psi]", p->name);
  }
  for (i = 0; i < want; ++i) {
    const double v = p->values[p->count == 1 ? 0 : i];
    if (!isfinite(v) || v < 0.0) {
      return fail(message, message_size, "%s: every value must be finite and >= 0", p->name);
    }
    out[i] = v;
  }
  return 0;
}

ROVSMC_PLUGIN_EXPORT unsigned rovsmc_plugin_abi_version(void) {
  return ROVSMC_PLUGIN_ABI_VERSION;
}

ROVSMC_PLUGIN_EXPORT int rovsmc_plugin_create(const rovsmc_plugin_parameter* parameters,
                                              size_t parameter_count,
                                              const rovsmc_plugin_vehicle* vehicle, double period,
                                              void** state, char* message, size_t message_size) {
  static const double kp_default[4] = {20.0, 20.0, 20.0, 5.0};
  static const double kd_default[4] = {10.0, 10.0, 10.0, 2.0};
  pd_state s;
  size_t i;
  memcpy(s.kp, kp_default, sizeof s.kp);
  memcpy(s.kd, kd_default, sizeof s.kd);
  s.filter_time_constant = 0.05;
  for (i = 0; i < parameter_count; ++i) {
    const rovsmc_plugin_parameter* p = &parameters[i];
    int bad;
    if (strcmp(p->name, "kp") == 0) {
      bad = read_gains(p, s.kp, 4, message, message_size);
    } else if (strcmp(p->name, "kd") == 0) {
      bad = read_gains(p, s.kd, 4, message, message_size);
    } else if (strcmp(p->name, "velocity_filter_time_constant") == 0) {
      bad = read_gains(p, &s.filter_time_constant, 1, message, message_size);
    } else {
      bad = fail(message, message_size,
                 "unknown parameter %s; allowed: kp, kd, velocity_filter_time_constant", p->name);
    }
    if (bad) return bad;
  }
  s.period = period;
  memcpy(s.restoring, vehicle->restoring, sizeof s.restoring);
  s.have_previous = 0;
  memset(s.previous_eta, 0, sizeof s.previous_eta);
  memset(s.eta_dot, 0, sizeof s.eta_dot);

  *state = malloc(sizeof s);
  if (*state == NULL) return fail(message, message_size, "%s", "out of memory");
  memcpy(*state, &s, sizeof s);
  return 0;
}

ROVSMC_PLUGIN_EXPORT void rovsmc_plugin_reset(void* state) {
  pd_state* s = (pd_state*)state;
  s->have_previous = 0;
  memset(s->previous_eta, 0, sizeof s->previous_eta);
  memset(s->eta_dot, 0, sizeof s->eta_dot);
}

ROVSMC_PLUGIN_EXPORT int rovsmc_plugin_update(void* state, const rovsmc_plugin_inputs* in,
                                              rovsmc_plugin_outputs* out, char* message,
                                              size_t message_size) {
  pd_state* s = (pd_state*)state;
  const double a = s->period / (s->period + s->filter_time_constant);
  const double c = cos(in->eta[3]), sn = sin(in->eta[3]);
  double f[4];
  int i;
  (void)message;
  (void)message_size;
  for (i = 0; i < 4; ++i) {
    if (s->have_previous) {
      double difference = in->eta[i] - s->previous_eta[i];
      if (i == 3) difference = wrap_pi(difference);
      s->eta_dot[i] += a * (difference / s->period - s->eta_dot[i]);
    }
    s->previous_eta[i] = in->eta[i];
  }
  s->have_previous = 1;
  for (i = 0; i < 4; ++i) {
    double e = in->eta_d[i] - in->eta[i];
    if (i == 3) e = wrap_pi(e);
    f[i] = s->kp[i] * e + s->kd[i] * (in->eta_d_dot[i] - s->eta_dot[i]);
  }
  /* J(psi)^T f: the earth-frame force in the body frame. */
  out->tau[0] = c * f[0] + sn * f[1] + s->restoring[0];
  out->tau[1] = -sn * f[0] + c * f[1] + s->restoring[1];
  out->tau[2] = f[2] + s->restoring[2];
  out->tau[3] = f[3] + s->restoring[3];
  return 0;
}

ROVSMC_PLUGIN_EXPORT void rovsmc_plugin_destroy(void* state) {
  free(state);
}
