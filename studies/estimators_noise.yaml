# ASMO, Levant and Kalman under sensor noise (issue 25): the paper's ANTSMC law on each
# estimator of scenarios/estimators_polaris.yaml, on POLARIS in the paper's Section IV
# experiment (nominal model 0.8 x Table I, d = 0.1 sin(0.2 pi t), 50 s, metrics after 10 s).
#
# - The measured position is eta + white Gaussian noise of std sensor.noise_std on every DOF
#   (m, rad), a new sample every plant step (0.2 ms); swept over 0, 1 and 5 mm (mrad), each with
#   three noise seeds: 9 grid points, 6 controllers.
# - The Kalman filter is run with three measurement_std (R) values, 0.1, 1 and 5 mm: the one
#   matched to the level is the filter "set to the sensor's noise" (the study cannot tie a
#   controller's key to a swept sensor key); the others show the cost of a mismatched R.
# - Metrics: velocity_estimate_rms (the estimator's error, per DOF) and tracking_rms.
#
# Run: rovsmc study studies/estimators_noise.yaml --threads 1 --out results/estimators_noise
# docs/baselines.md has the result (per noise level, from runs.csv).
base: ../scenarios/estimators_polaris.yaml
sweep:
  sensor.noise_std: {values: [0, 0.001, 0.005]}
  sensor.seed: {values: [1, 2, 3]}
spec: {tracking_rms_max: 0.005, chattering_max: 1000}
