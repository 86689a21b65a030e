# A 2-key sweep: model error (nominal_scale) against disturbance amplitude, 20-s runs, every
# controller; figures/study_sweep.png is a heat map of the median max-DOF tracking RMS.
# Run: rovsmc study studies/sweep_model_error.yaml --out results/sweep_model_error
set: [simulation.duration=20, simulation.settling_time=10]
controllers: [antsmc, ntsmc, smc]
sweep:
  nominal_scale: {linspace: [0.6, 1.4, 5]}
  disturbance.amplitude: {values: [0, 0.1, 0.2, 0.3, 0.4]}
spec: {tracking_rms_max: 0.005, chattering_max: 1000}
