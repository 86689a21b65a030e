simulation: {duration: 2, step: 0.001, log_interval: 0.01, settling_time: 1}
controllers:
  mine:
    preset: ntsmc
    law: {alpha: 7/5, gain: [3, 3, 2, 1], boundary_layer: 0.02}
