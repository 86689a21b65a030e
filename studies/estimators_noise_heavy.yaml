# studies/estimators_noise.yaml on the BlueROV2 Heavy: the paper's ANTSMC law (the Heavy's
# gains) on each estimator of scenarios/estimators_heavy.yaml, in the Section IV experiment of
# scenarios/bluerov2_heavy.yaml (nominal model 0.8 x the plant, 50 s, metrics after 10 s), the
# measured position with white Gaussian noise of std 0, 1 and 5 mm (mrad) on every DOF, a new
# sample every plant step, each with three noise seeds; the Kalman filter with measurement_std
# 0.1, 1 and 5 mm (the matched one is "set to the sensor's noise"; see estimators_noise.yaml).
#
# Run: rovsmc study studies/estimators_noise_heavy.yaml --threads 1 --out results/estimators_noise_heavy
# docs/baselines.md has the result (per noise level, from runs.csv).
base: ../scenarios/estimators_heavy.yaml
sweep:
  sensor.noise_std: {values: [0, 0.001, 0.005]}
  sensor.seed: {values: [1, 2, 3]}
spec: {tracking_rms_max: 0.005, chattering_max: 1000}
