simulation: {duration: 0.1, step: 0.001, log_interval: 0.01, settling_time: 0.05}
sensor: {noise_std: [0.001, 0.001, 0.002, 0.01], rate_hz: 100, latency: 0.002, seed: 7}
controllers:
  fast: {preset: antsmc, rate_hz: 200, substeps: 10, integrator: euler}
  slow: {preset: smc, rate_hz: 50}
