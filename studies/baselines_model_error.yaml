# Issue 25's baseline table on POLARIS: the paper's three controllers against ArduSub's PID
# (Sub defaults, and the gains of tunings/polaris_pid.yaml) across the model error of
# studies/model_error.yaml, on the same vehicles and seeds.
#
# - Base: scenarios/polaris_pid.yaml (the paper's Section IV scenario with pid and pid_tuned,
#   ArduSub's cascade on a Kalman filter, beside antsmc, ntsmc and smc).
# - The observer/controller model is fixed at Section IV's nominal model (0.8 x Table I), given
#   in full under set; every plant parameter of Table I except weight and buoyancy is scaled by
#   its own factor uniform in [0.7, 1.3]; the disturbance amplitude (all four DOF) uniform in
#   [0, 0.3] (paper: 0.1). The same draws as studies/model_error.yaml's first 100 samples.
# - The paper's 50-s runs, metrics after 10 s; the spec of studies/model_error.yaml.
#
# Run: rovsmc study studies/baselines_model_error.yaml --threads 1 --out results/baselines_model_error
# The BlueROV2 Heavy's: studies/baselines_model_error_heavy.yaml. docs/baselines.md has the result.
base: ../scenarios/polaris_pid.yaml
controllers: [antsmc, ntsmc, smc, pid, pid_tuned]
samples: 100
seed: 1
set:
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
spec: {tracking_rms_max: 0.005, chattering_max: 1000}
