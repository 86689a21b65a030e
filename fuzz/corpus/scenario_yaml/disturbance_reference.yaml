nominal_scale: 1
reference: {amplitude: [0.1, 0.1, 0, 0], frequency_hz: 0.05, phase: [0, 1.5707963267948966, 0, 0], offset: 0.5}
disturbance: {amplitude: 2, frequency_hz: [0.1, 0.2, 0.3, 0.4]}
simulation: {divergence_limit: 1e3, convergence_band: 0.02}
