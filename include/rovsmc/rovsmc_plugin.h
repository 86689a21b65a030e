/* The C interface of a controller plugin: a user's own controller, built as a shared library
 * and loaded by rovsmc with dlopen (rovsmc/plugin_controller.hpp; docs/plugins.md).
 *
 * A plugin is a shared library that defines these five functions with C linkage:
 *
 *   unsigned rovsmc_plugin_abi_version(void);        returns ROVSMC_PLUGIN_ABI_VERSION
 *   int  rovsmc_plugin_create(parameters, count, vehicle, period, &state, message, size);
 *   void rovsmc_plugin_reset(state);
 *   int  rovsmc_plugin_update(state, &inputs, &outputs, message, size);
 *   void rovsmc_plugin_destroy(state);
 *
 * and, optionally, a sixth, for a law evaluated continuously (law.update continuous):
 *
 *   int  rovsmc_plugin_evaluate(const state, &inputs, &outputs, message, size);
 *
 * which the host calls in every right-hand-side evaluation of the closed loop (every RK4 stage,
 * as the paper's own law runs) instead of update: it must not change the plugin's state (the
 * host may call it any number of times, at any of a step's stage times, in any order).
 *
 * The host calls rovsmc_plugin_abi_version() first, before any other function of the plugin,
 * and refuses the library if it does not return the host's ROVSMC_PLUGIN_ABI_VERSION. Then
 * create once per controller instance, update once per control period in time order (every
 * period, t increases by `period`), reset when a run restarts (the state as after create), and
 * destroy once. A plugin that includes this header has every definition checked against the
 * declarations below by its compiler.
 *
 * Why five exported functions and not one entry point returning a table of function pointers:
 * the library has one job (one controller), a C author writes five plain functions and the
 * compiler checks each against its prototype here, and a function left out is found by name
 * when the library is loaded ("missing symbol rovsmc_plugin_update"), where a table's NULL
 * entry would be found only by the host's check of each slot. The version function comes
 * first, so a library built against another version of this header is refused before any
 * struct of this header crosses the boundary. Version 2 (this one) added the estimator's
 * estimates and the measured heading's cosine and sine to the inputs, and the optional
 * rovsmc_plugin_evaluate; the host refuses a version-1 library with a message naming both
 * numbers (rebuild it against this header).
 *
 * Frames, units and signs (those of rovsmc, docs/model.md):
 *  - earth-fixed NED: x north, y east, z down [m]; psi the heading about z, from north towards
 *    east [rad]. eta = (x, y, z, psi). psi is not necessarily within [-pi, pi] (a vehicle
 *    that turned twice may be at psi near 4 pi): wrap differences of headings yourself.
 *  - body-fixed: X forward, Y starboard, Z down; tau = (X, Y, Z [N], N [N m]), the force and
 *    the moment about Z the thrusters are to produce, in the body frame at heading psi.
 *    J(psi) maps body velocities to earth rates: eta_dot = J(psi) nu, with J's upper-left
 *    block [[cos psi, -sin psi], [sin psi, cos psi]] and ones for z and psi; an earth-frame
 *    force f is the body force J(psi)^T f.
 *  - the kinetic equation is  M nu_dot + C(nu) nu + D(nu) nu + g = tau  (body frame), with
 *    the restoring vector g = (0, 0, W_B - W, 0) on the LEFT: a buoyant vehicle (W_B > W,
 *    g_z > 0) rises (z decreases) when unpowered, and holding depth needs tau_z = +g_z.
 *
 * Threads and state: keep all state in the object that create returns, none in globals. The
 * host may create several instances of one library (one per controller or per sample of a
 * study; dlopen shares one copy of the library's globals between them) and call update on
 * different instances from different threads at the same time; calls on one instance never
 * overlap. update is the real-time step: it should not allocate, block or do I/O.
 *
 * Errors: create and update return 0 on success and nonzero on failure, and may then write a
 * NUL-terminated message of at most message_size bytes (including the NUL) into `message`,
 * which the host names in its error together with the library's path. A failed create must
 * leave *state unset or NULL and hold no resources. A failed update, or any tau (or thrust
 * command) that is NaN or infinite, is a numerical fault of the run, reported like any other.
 *
 * C99 and C++: this header uses only <stddef.h>. */
#ifndef ROVSMC_ROVSMC_PLUGIN_H
#define ROVSMC_ROVSMC_PLUGIN_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** The version of this interface. The library's rovsmc_plugin_abi_version() returns the value
 * its source was compiled with; the host loads only a library whose version is its own. */
#define ROVSMC_PLUGIN_ABI_VERSION 2u

/** The most thrust commands an update may return (kMaxThrusters in rovsmc/types.hpp). */
#define ROVSMC_PLUGIN_MAX_THRUSTERS 12

/** Exported from the plugin (the default visibility, also under -fvisibility=hidden). */
#if defined(_WIN32)
#define ROVSMC_PLUGIN_EXPORT __declspec(dllexport)
#elif defined(__GNUC__)
#define ROVSMC_PLUGIN_EXPORT __attribute__((visibility("default")))
#else
#define ROVSMC_PLUGIN_EXPORT
#endif

/** One named parameter, from the scenario's `controllers.NAME.parameters` map: a scalar is
 * one value (count 1), a list is its values in order. The host owns name and values; they are
 * valid only during the call to create (copy what you keep). */
typedef struct rovsmc_plugin_parameter {
  const char* name;     /**< the key, NUL-terminated, e.g. "kp" */
  const double* values; /**< count values */
  size_t count;         /**< >= 1 */
} rovsmc_plugin_parameter;

/** The vehicle model the controller may use: the scenario's nominal model (the controller's
 * knowledge of the vehicle, which may differ from the simulated plant). Per DOF in the order
 * (surge u, sway v, heave w, yaw r). Hydrodynamic derivatives in Fossen's notation (SNAME),
 * negative for a real vehicle (rovsmc/vehicle.hpp, VehicleParameters). */
typedef struct rovsmc_plugin_vehicle {
  double mass;                 /**< m [kg] */
  double inertia_z;            /**< I_z [kg m^2] */
  double weight;               /**< W = m g [N], > 0 */
  double buoyancy;             /**< W_B [N], > 0 */
  double added_mass[4];        /**< X_udot, Y_vdot, Z_wdot [kg]; N_rdot [kg m^2] */
  double linear_damping[4];    /**< X_u, Y_v, Z_w [kg/s]; N_r [kg m^2/(s rad)] */
  double quadratic_damping[4]; /**< X_u|u|, Y_v|v|, Z_w|w| [kg/m]; N_r|r| [kg m^2/rad^2] */
  /** M's diagonal, (m - X_udot, m - Y_vdot, m - Z_wdot [kg], I_z - N_rdot [kg m^2]), eq. (3). */
  double inertia[4];
  /** g = (0, 0, W_B - W, 0) [N, N, N, N m], eq. (6), on the left of the kinetic equation. */
  double restoring[4];
  /** The number of thrusters of the layout (1..ROVSMC_PLUGIN_MAX_THRUSTERS): the count an
   * update that returns thrust commands must give. */
  int thruster_count;
} rovsmc_plugin_vehicle;

/** What one update (or evaluation) sees. */
typedef struct rovsmc_plugin_inputs {
  double t;      /**< time [s] (an evaluation: the RK4 stage's time) */
  double period; /**< the control period [s], > 0: the time to the next update (continuous:
                    the plant's step) */
  double eta[4]; /**< the measured position (x, y, z [m], psi [rad]), earth NED */
  /** cos psi and sin psi of the measured heading eta[3], as the host computes them for its
   * own law and observer (within about 1 ulp of cos and sin, not libm's bits: use these to
   * reproduce the host's law bit for bit). J(psi) of the header's top is [[cos_psi, -sin_psi],
   * [sin_psi, cos_psi]]. */
  double cos_psi;
  double sin_psi;
  /** The estimator's (controllers.NAME.observer.type) position estimate (x, y, z [m],
   * psi [rad]), earth NED: sliding_mode's eta_hat (integrated with the plant), levant's z0,
   * kalman's, or with ideal the measured position itself. */
  double eta_hat[4];
  /** The estimator's body velocity estimate (u, v, w [m/s], r [rad/s]), body frame:
   * sliding_mode's nu_hat, levant's earth rate rotated by the measured heading, kalman's, or
   * with ideal the true velocity (the upper bound). */
  double nu_hat[4];
  double eta_d[4];      /**< the reference position, same frame and units as eta */
  double eta_d_dot[4];  /**< its first time derivative [m/s, rad/s], earth */
  double eta_d_ddot[4]; /**< its second time derivative [m/s^2, rad/s^2], earth */
} rovsmc_plugin_inputs;

/** What one update returns. The host zeroes the struct before each update. */
typedef struct rovsmc_plugin_outputs {
  /** The body force and moment to apply, (X, Y, Z [N], N [N m]), body frame: the host
   * allocates it to the thrusters. Used when thrust_count is 0. */
  double tau[4];
  /** 0: the host allocates tau. Otherwise the plugin commands each thruster itself: the
   * vehicle's thruster_count forces [N] in thrust[0 .. thrust_count - 1], in the layout's
   * thruster order, and tau is ignored (the host still limits each force to its thruster's
   * range). */
  int thrust_count;
  double thrust[ROVSMC_PLUGIN_MAX_THRUSTERS];
} rovsmc_plugin_outputs;

/** The ABI version the library was compiled with: return ROVSMC_PLUGIN_ABI_VERSION. */
ROVSMC_PLUGIN_EXPORT unsigned rovsmc_plugin_abi_version(void);

/** Create one controller instance with `parameter_count` parameters (an unknown name or a bad
 * value should fail with a message naming it), the nominal vehicle and the control period
 * [s] (> 0). On success return 0 and set *state (it may be NULL if the plugin keeps no
 * state). On failure return nonzero and write a message. */
ROVSMC_PLUGIN_EXPORT int rovsmc_plugin_create(const rovsmc_plugin_parameter* parameters,
                                              size_t parameter_count,
                                              const rovsmc_plugin_vehicle* vehicle, double period,
                                              void** state, char* message, size_t message_size);

/** Return the instance to its state just after create (a new run starts). */
ROVSMC_PLUGIN_EXPORT void rovsmc_plugin_reset(void* state);

/** One control period: read `inputs`, write `outputs` (zeroed by the host). Return 0, or
 * nonzero with a message on a failure the run cannot continue from. */
ROVSMC_PLUGIN_EXPORT int rovsmc_plugin_update(void* state, const rovsmc_plugin_inputs* inputs,
                                              rovsmc_plugin_outputs* outputs, char* message,
                                              size_t message_size);

/** Free the instance (state as create set it). */
ROVSMC_PLUGIN_EXPORT void rovsmc_plugin_destroy(void* state);

/** Optional: the law at one instant, for law.update continuous (the host then calls it in every
 * RK4 stage of the closed loop, from the stage's state, and never calls update). Pure: read
 * `state` (as create or reset left it), `inputs`, write `outputs` (zeroed by the host); it
 * must not change anything the next call could see. Return 0, or nonzero with a message (a
 * numerical fault of the run). A library without it runs sampled only: a continuous request
 * is refused at load, naming this function. */
ROVSMC_PLUGIN_EXPORT int rovsmc_plugin_evaluate(const void* state,
                                                const rovsmc_plugin_inputs* inputs,
                                                rovsmc_plugin_outputs* outputs, char* message,
                                                size_t message_size);

/** The types of the six functions, for a host that resolves them with dlsym. */
typedef unsigned (*rovsmc_plugin_abi_version_fn)(void);
typedef int (*rovsmc_plugin_create_fn)(const rovsmc_plugin_parameter*, size_t,
                                       const rovsmc_plugin_vehicle*, double, void**, char*, size_t);
typedef void (*rovsmc_plugin_reset_fn)(void*);
typedef int (*rovsmc_plugin_update_fn)(void*, const rovsmc_plugin_inputs*, rovsmc_plugin_outputs*,
                                       char*, size_t);
typedef void (*rovsmc_plugin_destroy_fn)(void*);
typedef int (*rovsmc_plugin_evaluate_fn)(const void*, const rovsmc_plugin_inputs*,
                                         rovsmc_plugin_outputs*, char*, size_t);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* ROVSMC_ROVSMC_PLUGIN_H */
