# The simulation study of Section IV of Wang, Gu, Gao and Zhu, "Multivariable output feedback
# adaptive terminal sliding mode control for underwater vehicles": the POLARIS ROV of Table I
# tracks eta_d = 0.1 sin(0.1 pi t) under the disturbance d = 0.1 sin(0.2 pi t), with a nominal
# model 20% smaller than the plant, for the three observer-controller pairs of Table II.
#
# This file is also the built-in default scenario (compiled into the library when it is built)
# and lists every key with its default (tests/test_scenario.cpp checks it against the field
# lists; docs/scenario-keys.md has the allowed ranges). In a scenario file every key is optional
# and takes the value below, except `controllers`: a file's controllers map replaces this set.
# Per-DOF values (x, y, z, psi or u, v, w, r) are a number for all four or a list of four.
# Numbers may be fractions such as 9/7. Units are SI, angles in rad unless the key says deg.

simulation:
  duration: 50                      # [s]; not stated in the paper: 2.5 reference periods
  step: 0.0002                      # fixed RK4 step [s] (Section IV)
  log_interval: 0.001               # time between log rows [s], a multiple of step
  settling_time: 10                 # metrics after this time count as steady state [s]
  convergence_band: 0.01            # |eta - eta_d| band for the convergence time [m, rad]
  observer_convergence_band: 0.001  # |eta - eta_hat| band [m, rad]
  divergence_limit: 1.0e6           # a state component beyond this stops the run
  log_commands: false               # append the commands f1_cmd..fN_cmd to the CSV
  allocation_metrics: false         # allocation residual metrics for the pseudo-inverse too

vehicle:                            # Table I (POLARIS ROV), the true plant
  mass: 5.1                         # m [kg]
  weight: 50                        # W [N]
  buoyancy: 50.4                    # W_B [N]
  inertia_z: 0.9                    # I_z [kg m^2]
  added_mass:                       # [kg]; N_rdot [kg m^2]
    X_udot: -3.3
    Y_vdot: -4.3
    Z_wdot: -6.4
    N_rdot: -1.8
  linear_damping:                   # [kg/s]; N_r [kg m^2/(s rad)]
    X_u: -11.2
    Y_v: -13.5
    Z_w: -16.5
    N_r: -9.6
  quadratic_damping:                # X_u|u| ... [kg/m]; N_r|r| [kg m^2/rad^2]
    X_uu: -3.2
    Y_vv: -2.7
    Z_ww: -3.5
    N_rr: -1.3

# Another vehicle: `vehicle: NAME_OR_PATH` in place of the map above loads a vehicle file, its
# sections vehicle and thrusters (built in: polaris, this one; bluerov2_heavy; or a path
# relative to this file; see docs/vehicles.md). Keys given here in `thrusters:` apply on top.

thrusters:                          # eq. (7) and Table I
  angle_deg: 30                     # a, horizontal thrusters to the surge axis [deg]
  lever_arm: 0.1                    # L, yaw moment arm [m]
  max_forward: 1.6                  # tau_fmax [N]
  max_backward: -3.2                # tau_bmax [N]
  time_constant: 0.2                # propeller lag T_thr [s] (Section IV)
  saturate: true                    # clamp each command to [max_backward, max_forward]
  # Or any layout of 1 to 12 thrusters in place of angle_deg and lever_arm (which are then
  # refused): body frame x forward, y starboard, z down; position [m] a point on the line of
  # thrust, direction normalized when read. A thruster's missing max_forward, max_backward and
  # time_constant are the three above. B must actuate surge, sway, heave and yaw (rank 4).
  # --set names a thruster by its name: --set thrusters.layout.fl.max_forward=2.
  # layout:
  #   - {name: fl, position: [0.2, -0.1, 0], direction: [1, 1, 0]}
  #   - {name: fr, position: [0.2, 0.1, 0], direction: [1, -1, 0]}
  #   - {name: rl, position: [-0.2, -0.1, 0], direction: [1, -1, 0]}
  #   - {name: rr, position: [-0.2, 0.1, 0], direction: [1, 1, 0]}
  #   - {name: v, position: [0, 0, 0], direction: [0, 0, 1], max_backward: -1.6}
  allocation:                       # tau -> commands (docs/allocation.md)
    method: pseudoinverse           # clamp(B+ tau) (eq. 7); wls: bounded weighted least squares
    dof_weights: 1                  # wls: W_tau of (X, Y, Z, N); the heavier DOF wins
    thrust_weights: 1               # wls: W_f, one number or one per thruster
    gamma: 1.0e-12                  # wls: min |W_tau (B f - tau)|^2 + gamma |W_f f|^2
    max_iterations: 100             # wls: active-set iterations per solve

# Section IV: the observer and the controller use every Table I parameter scaled by 0.8
# ("20% smaller than those used in ROV's model").
nominal_scale: 0.8
# Or give the model itself, for a model error that differs per parameter: a block
# `nominal_vehicle:` with the keys of `vehicle`, in absolute values (a missing key keeps its
# value in 0.8 x vehicle). nominal_scale must then be left at 0.8: it is not used.
# `nominal_vehicle: NAME_OR_PATH` is a vehicle file's vehicle section as that model (the file's
# thrusters are not used: the controller allocates with the plant's thrusters above).

# Section IV: eta_d = 0.1 sin(0.1 pi t) on all four DOF [m, rad].
# Each DOF: offset + amplitude sin(2 pi frequency_hz t + phase).
reference:
  amplitude: 0.1
  frequency_hz: 0.05
  phase: 0
  offset: 0

# Section IV: d = 0.1 sin(0.2 pi t) on all four DOF, earth-fixed [N, N m].
disturbance:
  amplitude: 0.1
  frequency_hz: 0.1
  phase: 0
  offset: 0

# Section IV: eta(0) = -0.2, nu(0) = 0, eta_hat(0) = 0, nu_hat(0) = -0.2.
initial:
  eta: -0.2
  nu: 0
  eta_hat: 0
  nu_hat: -0.2

# The measured position, what the observer gets instead of eta (docs/sensors.md). Section IV
# measures eta exactly: this ideal sensor changes nothing. Each sample is eta + bias + noise,
# rounded to a multiple of `quantization`, delivered `latency` after it is taken and held until
# the next delivery. Parsed and validated; the simulation does not use it yet.
sensor:
  noise_std: 0                      # white Gaussian noise per sample, std [m, rad]
  bias: 0                           # constant offset [m, rad]
  quantization: 0                   # resolution [m, rad]; 0: none
  rate_hz: 0                        # samples per second, 1 / (n step); 0: one every step
  latency: 0                        # from sampling to delivery [s], a multiple of step
  seed: 1                           # of the noise: an integer in [0, 2^64 - 1]

# The ocean current (not in the paper: none), earth-fixed (NED); the plant moves in it through
# nu_r = nu - nu_c, the controller's nominal model knows nothing of it. docs/model.md.
current:
  speed: 0                          # horizontal speed of the constant part [m/s]
  direction: 0                      # where it flows to, from north towards east [rad]
  vertical: 0                       # down component of the constant part [m/s]
  gauss_markov:                     # per earth axis: dx/dt = -x/T + noise, std 0: none
    x: {time_constant: 60, std: 0, seed: 1, limit: 1}   # [s], [m/s], integer, [m/s]
    y: {time_constant: 60, std: 0, seed: 2, limit: 1}
    z: {time_constant: 60, std: 0, seed: 3, limit: 1}
    sample_period: 0.1              # knot spacing of the exact discretization [s]

# Table II. Each controller takes its missing keys from `preset: antsmc | ntsmc | smc | pid`, which
# defaults to the controller's name. A gain (observer.gamma2, law.gain) is a number or list
# (fixed), or {adaptive: true, rate: p, leakage: eps, initial: k(0)}: k_dot = p (-eps k + |s|).
# A controller runs continuously, as in the paper, unless it has `rate_hz: R` (sampled at R Hz,
# its command held between samples; optional `substeps: N` and `integrator: rk4 | euler`, see
# docs/kernel.md). `observer.type` and `law.type` compose other estimators and laws (ArduSub's
# PID, Levant, Kalman; docs/baselines.md).
controllers:
  antsmc:                           # ASMO (eq. 36) + adaptive NTSMC law (eqs. 37-41)
    observer:
      type: sliding_mode            # the paper's observer (docs/baselines.md: the others)
      gamma1: 8
      filter_time_constant: 0.005   # equivalent-injection low-pass T_f [s], not in the paper
      gamma2: {adaptive: true, rate: 9, leakage: 0.05, initial: 0}  # p0, eps0, gamma2_hat(0)
    law:
      type: tsm                     # the paper's law (docs/baselines.md: pid)
      alpha: 9/7
      beta: 1
      k1: 1
      k2: 1
      phi: 3/7
      boundary_layer: 0             # Delta of eq. (65); 0 switches with sgn(s)
      gain: {adaptive: true, rate: 9, leakage: 0.05, initial: 0}    # p, eps, K_hat(0)
  ntsmc:                            # SMO (eq. 62) + NTSMC (eq. 63)
    observer:
      type: sliding_mode
      gamma1: 8
      gamma2: 3
      filter_time_constant: 0.005
    law:
      type: tsm
      alpha: 9/7
      beta: 1
      k1: 0
      k2: 0
      phi: 3/7                      # not used: k2 = 0
      gain: 3                       # K
      boundary_layer: 0
  smc:                              # SMO (eq. 62) + SMC (eq. 64)
    observer:
      type: sliding_mode
      gamma1: 8
      gamma2: 3
      filter_time_constant: 0.005
    law:
      type: tsm
      alpha: 1
      beta: 1
      k1: 0
      k2: 0
      phi: 3/7                      # not used: k2 = 0
      gain: 3
      boundary_layer: 0
