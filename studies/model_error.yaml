# The paper's question at scale: how often does each controller meet a tracking spec when the
# vehicle differs from the one it was designed for?
#
# - Every plant parameter of Table I except weight and buoyancy (whose 0.4 N balance a +-30 %
#   change would turn into a 15 N heave force, beyond the thrusters) is scaled independently by
#   a factor uniform in [0.7, 1.3] of the paper's value.
# - The observer/controller model error: nominal_scale (nominal model = nominal_scale x plant,
#   paper 0.8) uniform in [0.7, 1.3], i.e. +-30 % model error.
# - The disturbance amplitude (all four DOF together) uniform in [0, 0.3] (paper: 0.1).
#
# Run: rovsmc study studies/model_error.yaml --threads 2 --out results/model_error
# (3000 runs of 50 s; about 9 minutes on two cores). See docs/studies.md for the result.
base: ../scenarios/paper.yaml
controllers: [antsmc, ntsmc, smc]
samples: 1000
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
  nominal_scale: {uniform: [0.7, 1.3]}
  disturbance.amplitude: {uniform: [0, 0.3]}
# Success: the run is ok and, on every DOF, tracking RMS after settling <= 5 mm (rad) and the
# chattering index (total variation of tau per second) <= 1000 N/s.
spec: {tracking_rms_max: 0.005, chattering_max: 1000}
keep_worst: 3
