common: &g {gamma1: 8, gamma2: 3, filter_time_constant: 0.005}
controllers:
  a: {preset: smc, observer: *g}
  b: {preset: antsmc}
