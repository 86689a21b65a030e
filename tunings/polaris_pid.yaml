# ArduSub's PID (preset pid: the cascade on a Kalman filter) tuned for POLARIS, which the Sub
# defaults do not hold (docs/baselines.md): ArduSub's output does not know the mass (1 g of
# acceleration demand is full thrust), and POLARIS's thrust per mass is a small fraction of the
# BlueROV2's (surge about 1/7, heave 1/30, yaw 1/160), so its loop gains are that much smaller.
#
# - Base: scenarios/polaris_pid.yaml (the paper's scenario with the PID beside the paper's
#   three); the controller tuned is `pid`, starting from the Sub defaults. Runs shortened to
#   30 s (metrics over [10, 30] s, one reference period) to keep the tuning to minutes.
# - The observer/controller model is fixed at Section IV's nominal model (0.8 x Table I), as in
#   studies/model_error.yaml (the PID itself uses no model; its Kalman filter does); the plant's
#   14 mass and damping parameters are each drawn within +-30 % of Table I, the disturbance up
#   to three times the paper's. 8 vehicles to tune on, 32 other draws held out.
# - Tuned: the ten gains of the cascade that set its loop gains (position, velocity, the heave
#   acceleration loop, yaw angle and rate), each on a log scale from a tenth of the Sub default
#   to 10x it (position_z_p, angle_yaw_p), 30x (position_xy_p), 50x (velocity_xy_i,
#   velocity_z_p, acceleration_z_i, rate_yaw_i) or 100x (velocity_xy_p, acceleration_z_p,
#   rate_yaw_p: the loops POLARIS's small thrust divides most).
# - Objective: the mean over the samples of the tracking RMS summed over the four DOF (a smooth
#   function of the gains; the max over the DOF stalled BOBYQA at 74 mm); constraint: the
#   chattering index (max-DOF total variation of tau per second) within the model-error study's
#   spec, 1000 N/s, on every sample, as a penalty. Subplex (robust to a kinked score), 500
#   evaluations: 141 s of wall time on one thread (117 s of CPU), the machine shared.
#
# Run: rovsmc tune tunings/polaris_pid.yaml --threads 1 --out results/tune_polaris_pid
# docs/baselines.md has the result; scenarios/polaris_pid.yaml's pid_tuned has the tuned gains.
base: ../scenarios/polaris_pid.yaml
controller: pid
set:
  - simulation.duration=30
  - nominal_vehicle.mass=4.08
  - nominal_vehicle.weight=40
  - nominal_vehicle.buoyancy=40.32
  - nominal_vehicle.inertia_z=0.72
  - nominal_vehicle.added_mass.X_udot=-2.64
  - nominal_vehicle.added_mass.Y_vdot=-3.44
  - nominal_vehicle.added_mass.Z_wdot=-5.12
  - nominal_vehicle.added_mass.N_rdot=-1.44
  - nominal_vehicle.linear_damping.X_u=-8.96
  - nominal_vehicle.linear_damping.Y_v=-10.8
  - nominal_vehicle.linear_damping.Z_w=-13.2
  - nominal_vehicle.linear_damping.N_r=-7.68
  - nominal_vehicle.quadratic_damping.X_uu=-2.56
  - nominal_vehicle.quadratic_damping.Y_vv=-2.16
  - nominal_vehicle.quadratic_damping.Z_ww=-2.8
  - nominal_vehicle.quadratic_damping.N_rr=-1.04
tune:
  controllers.pid.law.position_xy_p: {min: 0.1, max: 30, scale: log}
  controllers.pid.law.velocity_xy_p: {min: 0.1, max: 100, scale: log}
  controllers.pid.law.velocity_xy_i: {min: 0.05, max: 25, scale: log}
  controllers.pid.law.position_z_p: {min: 0.3, max: 30, scale: log}
  controllers.pid.law.velocity_z_p: {min: 0.8, max: 400, scale: log}
  controllers.pid.law.acceleration_z_p: {min: 0.05, max: 50, scale: log}
  controllers.pid.law.acceleration_z_i: {min: 0.01, max: 5, scale: log}
  controllers.pid.law.angle_yaw_p: {min: 0.6, max: 60, scale: log}
  controllers.pid.law.rate_yaw_p: {min: 0.018, max: 18, scale: log}
  controllers.pid.law.rate_yaw_i: {min: 0.0018, max: 0.9, scale: log}
samples:
  count: 8
  held_out: 32
  seed: 1
  vary:
    vehicle.mass: {scale_uniform: [0.7, 1.3]}
    vehicle.inertia_z: {scale_uniform: [0.7, 1.3]}
    vehicle.added_mass.X_udot: {scale_uniform: [0.7, 1.3]}
    vehicle.added_mass.Y_vdot: {scale_uniform: [0.7, 1.3]}
    vehicle.added_mass.Z_wdot: {scale_uniform: [0.7, 1.3]}
    vehicle.added_mass.N_rdot: {scale_uniform: [0.7, 1.3]}
    vehicle.linear_damping.X_u: {scale_uniform: [0.7, 1.3]}
    vehicle.linear_damping.Y_v: {scale_uniform: [0.7, 1.3]}
    vehicle.linear_damping.Z_w: {scale_uniform: [0.7, 1.3]}
    vehicle.linear_damping.N_r: {scale_uniform: [0.7, 1.3]}
    vehicle.quadratic_damping.X_uu: {scale_uniform: [0.7, 1.3]}
    vehicle.quadratic_damping.Y_vv: {scale_uniform: [0.7, 1.3]}
    vehicle.quadratic_damping.Z_ww: {scale_uniform: [0.7, 1.3]}
    vehicle.quadratic_damping.N_rr: {scale_uniform: [0.7, 1.3]}
    disturbance.amplitude: {uniform: [0, 0.3]}
objective: {metric: tracking_rms.sum, aggregate: mean}
constraints:
  - {metric: tau_total_variation.max, aggregate: max, max: 1000}
optimizer: {algorithm: subplex, max_evaluations: 500}
