# The experiment of Section IV on the BlueROV2 Heavy (scenarios/bluerov2_heavy.yaml: eta_d =
# 0.1 sin(0.1 pi t) on every DOF, d = 0.1 sin(0.2 pi t), the nominal model 0.8 x the plant, from
# the paper's initial values, the paper's three observer-controller pairs with the Heavy's yaw
# gains) in an ocean current: 0.3 m/s flowing towards 0.6 rad (north-north-east), plus a
# first-order Gauss-Markov part on the two horizontal earth axes (std 0.05 m/s, time constant
# 30 s, clamped to 0.15 m/s). The plant moves in it through nu_r = nu - nu_c (docs/model.md,
# "Ocean current"); the controller's nominal model knows nothing of it: to the controller the
# current is one more disturbance, of about 2.4 N in surge at 0.3 m/s. docs/model.md has the
# tracking RMS with and without the current.
#
#   rovsmc run --scenario scenarios/bluerov2_heavy_current.yaml --out out/heavy_current

vehicle: bluerov2_heavy

current:
  speed: 0.3
  direction: 0.6
  gauss_markov:
    x: {time_constant: 30, std: 0.05, seed: 1, limit: 0.15}
    y: {time_constant: 30, std: 0.05, seed: 2, limit: 0.15}
    sample_period: 0.1

controllers:
  antsmc:
    law:
      k1: [1, 1, 1, 5]
      k2: [1, 1, 1, 5]
  ntsmc: {}
  smc: {}
