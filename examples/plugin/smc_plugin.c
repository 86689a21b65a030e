/* The paper's SMC law (Wang et al., eq. 64: the law of eqs. (37)-(41) with alpha = 1 and no
 * power term) as a plugin, on the estimator's estimates (rovsmc/rovsmc_plugin.h, ABI 2;
 * docs/plugins.md, "Reproducing smc"). With law.update continuous on the sliding_mode observer it
 * reproduces rovsmc's own `smc` controller (tests/test_plugin_smc.cpp).
 *
 * At the measured heading psi (c = cos psi, s = sin psi from the inputs), with eta_hat, nu_hat
 * the estimates and (eta_d, eta_d_dot, eta_d_ddot) the reference:
 *
 *   e1     = eta_hat - eta_d,   e2 = J(psi) nu_hat - eta_d_dot            (earth)
 *   s      = e1 + beta . e2                                             (eq. 39, alpha = 1)
 *   a      = eta_d_ddot - J_dot nu_hat - [(k1 . s + e2) / beta + K . sgn(s)]
 *            (sat(s / Delta) instead of sgn(s) where a boundary layer Delta > 0 is set)
 *   tau    = M0 J^T a + C0(nu_hat) nu_hat + D0(nu_hat) nu_hat + g0        (body)
 *
 * with J_dot nu_hat = r_hat dJ/dpsi nu_hat and M0, C0, D0, g0 the nominal model of create.
 * Every operation is written in the order of rovsmc's ControlLaw (src/control_law.hpp,
 * evaluate_as; VehicleModel::bias_forces; rotate, rotate_transposed), so that with the same
 * compiler flags (no FP contraction) the same inputs give the same bits.
 *
 * The law keeps no state: update and evaluate are the same function (so it runs sampled too). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rovsmc/rovsmc_plugin.h"

typedef struct smc_state {
  double beta[4];               /* surface weight [s], > 0 */
  double beta_alpha_inverse[4]; /* 1 / (beta alpha), alpha = 1 */
  double k1[4];                 /* linear reaching gain [1/s], >= 0 */
  double gain[4];               /* the switching gain K [m/s^2, rad/s^2], >= 0 */
  double boundary_inverse[4];   /* 1 / Delta where Delta > 0, else 0 (sgn) */
  double inertia[4];            /* M0's diagonal */
  double linear_damping[4];     /* X_u, Y_v, Z_w, N_r */
  double quadratic_damping[4];  /* X_u|u|, ... */
  double restoring[4];          /* g0 */
  double coriolis_first[4];     /* (-M1, M2, 0, M1), M1 = m - Y_vdot, M2 = m - X_udot */
  double coriolis_second[4];    /* (0, 0, 0, M2) */
} smc_state;

/* One value or four, each finite and >= minimum (exclusive when `positive`). */
static int read_per_dof(const rovsmc_plugin_parameter* p, double out[4], int positive,
                        char* message, size_t message_size) {
  size_t i;
  if (p->count != 1 && p->count != 4) {
    snprintf(message, message_size, "%s: wants one value or four [x, y, z, psi]", p->name);
    return 1;
  }
  for (i = 0; i < 4; ++i) {
    const double v = p->values[p->count == 1 ? 0 : i];
    if (!isfinite(v) || v < 0.0 || (positive && v == 0.0)) {
      snprintf(message, message_size, "%s: %g is not %s", p->name, v,
               positive ? "positive and finite" : "finite and >= 0");
      return 1;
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
  smc_state* s = (smc_state*)calloc(1, sizeof *s);
  size_t i;
  double boundary_layer[4] = {0.0, 0.0, 0.0, 0.0};
  double m1, m2;
  (void)period;
  if (s == NULL) {
    snprintf(message, message_size, "out of memory");
    return 1;
  }
  /* The paper's smc preset (Table II): beta 1, k1 0, K 3, no boundary layer. */
  for (i = 0; i < 4; ++i) {
    s->beta[i] = 1.0;
    s->k1[i] = 0.0;
    s->gain[i] = 3.0;
  }
  for (i = 0; i < parameter_count; ++i) {
    const rovsmc_plugin_parameter* p = &parameters[i];
    int bad;
    if (strcmp(p->name, "beta") == 0) {
      bad = read_per_dof(p, s->beta, 1, message, message_size);
    } else if (strcmp(p->name, "k1") == 0) {
      bad = read_per_dof(p, s->k1, 0, message, message_size);
    } else if (strcmp(p->name, "gain") == 0) {
      bad = read_per_dof(p, s->gain, 0, message, message_size);
    } else if (strcmp(p->name, "boundary_layer") == 0) {
      bad = read_per_dof(p, boundary_layer, 0, message, message_size);
    } else {
      snprintf(message, message_size,
               "unknown parameter %s (allowed: beta, k1, gain, boundary_layer)", p->name);
      bad = 1;
    }
    if (bad) {
      free(s);
      return 2;
    }
  }
  m1 = vehicle->mass - vehicle->added_mass[1];
  m2 = vehicle->mass - vehicle->added_mass[0];
  for (i = 0; i < 4; ++i) {
    s->beta_alpha_inverse[i] = 1.0 / (s->beta[i] * 1.0);
    s->boundary_inverse[i] = boundary_layer[i] > 0.0 ? 1.0 / boundary_layer[i] : 0.0;
    s->inertia[i] = vehicle->inertia[i];
    s->linear_damping[i] = vehicle->linear_damping[i];
    s->quadratic_damping[i] = vehicle->quadratic_damping[i];
    s->restoring[i] = vehicle->restoring[i];
  }
  s->coriolis_first[0] = -m1;
  s->coriolis_first[1] = m2;
  s->coriolis_first[2] = 0.0;
  s->coriolis_first[3] = m1;
  s->coriolis_second[0] = 0.0;
  s->coriolis_second[1] = 0.0;
  s->coriolis_second[2] = 0.0;
  s->coriolis_second[3] = m2;
  *state = s;
  return 0;
}

ROVSMC_PLUGIN_EXPORT void rovsmc_plugin_reset(void* state) {
  (void)state; /* no state changes after create */
}

/* sgn with sgn(0) = sgn(NaN) = 0, as rovsmc's (1 where x > 0, minus 1 where x < 0). */
static double sgn(double x) {
  return (x > 0.0 ? 1.0 : 0.0) - (x < 0.0 ? 1.0 : 0.0);
}

/* std::clamp(x, -1, 1) as rovsmc's sat (NaN and -0 pass through). */
static double sat(double x) {
  return x < -1.0 ? -1.0 : (1.0 < x ? 1.0 : x);
}

ROVSMC_PLUGIN_EXPORT int rovsmc_plugin_evaluate(const void* state, const rovsmc_plugin_inputs* in,
                                                rovsmc_plugin_outputs* out, char* message,
                                                size_t message_size) {
  const smc_state* p = (const smc_state*)state;
  const double c = in->cos_psi;
  const double s = in->sin_psi;
  const double* nu = in->nu_hat;
  double earth_velocity[4], desired[4], jdot_nu[4], body[4];
  int i;
  (void)message;
  (void)message_size;
  /* J(psi) nu_hat (rotate). */
  earth_velocity[0] = c * nu[0] - s * nu[1];
  earth_velocity[1] = s * nu[0] + c * nu[1];
  earth_velocity[2] = nu[2];
  earth_velocity[3] = nu[3];
  /* J_dot nu_hat = r_hat dJ/dpsi nu_hat. */
  jdot_nu[0] = nu[3] * (-s * nu[0] - c * nu[1]);
  jdot_nu[1] = nu[3] * (c * nu[0] - s * nu[1]);
  jdot_nu[2] = 0.0;
  jdot_nu[3] = 0.0;
  for (i = 0; i < 4; ++i) {
    const double e1 = in->eta_hat[i] - in->eta_d[i];
    const double e2 = earth_velocity[i] - in->eta_d_dot[i];
    const double surface = e1 + p->beta[i] * e2;
    /* rovsmc adds k2 sig(s)^phi with k2 = 0: a zero of the sign of s (for a finite s), which
     * keeps the sums' zeros of the same sign; here too. */
    const double power = isfinite(surface) ? (surface < 0.0 ? -0.0 : 0.0) : surface * 0.0;
    const double switching =
        p->boundary_inverse[i] > 0.0 ? sat(surface * p->boundary_inverse[i]) : sgn(surface);
    const double reaching =
        (p->k1[i] * surface + power + e2) * p->beta_alpha_inverse[i] + p->gain[i] * switching;
    desired[i] = in->eta_d_ddot[i] - jdot_nu[i] - reaching;
  }
  /* J(psi)^T desired (rotate_transposed). */
  body[0] = c * desired[0] + s * desired[1];
  body[1] = -s * desired[0] + c * desired[1];
  body[2] = desired[2];
  body[3] = desired[3];
  /* C0(nu) nu = (-M1 v r, M2 u r, 0, M1 v u - M2 u v), as VehicleModel::coriolis_times forms it
   * on four lanes: (first_i x_i) y_i - (second_i x'_i) y'_i, the absent factors zero. */
  {
    const double u = nu[0], v = nu[1], r = nu[3];
    const double x[4] = {v, u, 0.0, v}, y[4] = {r, r, 0.0, u};
    const double x2[4] = {0.0, 0.0, 0.0, u}, y2[4] = {0.0, 0.0, 0.0, v};
    for (i = 0; i < 4; ++i) {
      const double coriolis =
          (p->coriolis_first[i] * x[i]) * y[i] - (p->coriolis_second[i] * x2[i]) * y2[i];
      /* D0(nu) = -(X_u + X_u|u| |u|) per DOF; bias = C0 nu + D0 nu + g0 (bias_forces). */
      const double damping = -(p->linear_damping[i] + p->quadratic_damping[i] * fabs(nu[i]));
      const double bias = coriolis + damping * nu[i] + p->restoring[i];
      out->tau[i] = p->inertia[i] * body[i] + bias;
    }
  }
  out->thrust_count = 0;
  return 0;
}

ROVSMC_PLUGIN_EXPORT int rovsmc_plugin_update(void* state, const rovsmc_plugin_inputs* inputs,
                                              rovsmc_plugin_outputs* outputs, char* message,
                                              size_t message_size) {
  return rovsmc_plugin_evaluate(state, inputs, outputs, message, message_size);
}

ROVSMC_PLUGIN_EXPORT void rovsmc_plugin_destroy(void* state) {
  free(state);
}
