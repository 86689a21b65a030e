# Issue 25's baseline table on the BlueROV2 Heavy: the paper's three controllers (the Heavy's
# gains of scenarios/bluerov2_heavy.yaml) against ArduSub's PID with its Sub defaults on a
# Kalman filter (preset pid), across model error, on the same vehicles and seeds.
#
# - Base: scenarios/baselines_heavy.yaml (the Section IV experiment on the Heavy: eta_d =
#   0.1 sin(0.1 pi t), d = 0.1 sin(0.2 pi t), from eta = -0.2, 50 s, the ideal sensor).
# - The observer/controller model is fixed at 0.8 x the vehicle file's Heavy (the model error of
#   Section IV, as in baselines_heavy.yaml, where nominal_scale is 0.8), given in full under set;
#   the plant's 12 nonzero mass and damping parameters are each scaled by their own factor
#   uniform in [0.7, 1.3] (Y_v and N_r are 0 in the vehicle file and stay 0; weight and buoyancy
#   are not drawn); the disturbance amplitude uniform in [0, 0.3] (paper: 0.1).
# - The spec of studies/model_error.yaml.
#
# Run: rovsmc study studies/baselines_model_error_heavy.yaml --threads 1 --out results/baselines_model_error_heavy
# docs/baselines.md has the result.
base: ../scenarios/baselines_heavy.yaml
controllers: [antsmc, ntsmc, smc, pid]
samples: 100
seed: 1
set:
  - nominal_vehicle.mass=10.8
  - nominal_vehicle.weight=106.056
  - nominal_vehicle.buoyancy=105.2704
  - nominal_vehicle.inertia_z=0.296
  - nominal_vehicle.added_mass.X_udot=-5.088
  - nominal_vehicle.added_mass.Y_vdot=-5.696
  - nominal_vehicle.added_mass.Z_wdot=-14.944
  - nominal_vehicle.added_mass.N_rdot=-0.1776
  - nominal_vehicle.linear_damping.X_u=-10.96
  - nominal_vehicle.linear_damping.Y_v=0
  - nominal_vehicle.linear_damping.Z_w=-26.4
  - nominal_vehicle.linear_damping.N_r=0
  - nominal_vehicle.quadratic_damping.X_uu=-112.8
  - nominal_vehicle.quadratic_damping.Y_vv=-173.6
  - nominal_vehicle.quadratic_damping.Z_ww=-152
  - nominal_vehicle.quadratic_damping.N_rr=-1.2
vary:
  vehicle.mass: {scale_uniform: [0.7, 1.3]}
  vehicle.inertia_z: {scale_uniform: [0.7, 1.3]}
  vehicle.added_mass.X_udot: {scale_uniform: [0.7, 1.3]}
  vehicle.added_mass.Y_vdot: {scale_uniform: [0.7, 1.3]}
  vehicle.added_mass.Z_wdot: {scale_uniform: [0.7, 1.3]}
  vehicle.added_mass.N_rdot: {scale_uniform: [0.7, 1.3]}
  vehicle.linear_damping.X_u: {scale_uniform: [0.7, 1.3]}
  vehicle.linear_damping.Z_w: {scale_uniform: [0.7, 1.3]}
  vehicle.quadratic_damping.X_uu: {scale_uniform: [0.7, 1.3]}
  vehicle.quadratic_damping.Y_vv: {scale_uniform: [0.7, 1.3]}
  vehicle.quadratic_damping.Z_ww: {scale_uniform: [0.7, 1.3]}
  vehicle.quadratic_damping.N_rr: {scale_uniform: [0.7, 1.3]}
  disturbance.amplitude: {uniform: [0, 0.3]}
spec: {tracking_rms_max: 0.005, chattering_max: 1000}
