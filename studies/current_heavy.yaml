# How strong a current can the paper's controllers hold the BlueROV2 Heavy in? The Section IV
# experiment of scenarios/bluerov2_heavy_current.yaml (eta_d = 0.1 sin(0.1 pi t), the
# disturbance d, the nominal model 0.8 x the plant, 50 s, metrics after 10 s) with the constant
# part of the current drawn: its speed uniform in [0, 0.5] m/s and the direction it flows to
# uniform in [-pi, pi] rad (from north towards east); the Gauss-Markov part (std 0.05 m/s on
# the horizontal axes, T 30 s) as in the scenario. The controller's model knows no current.
#
# Run: rovsmc study studies/current_heavy.yaml --threads 2 --out results/current_heavy
# docs/model.md ("Ocean current") has the result.
base: ../scenarios/bluerov2_heavy_current.yaml
samples: 100
seed: 1
vary:
  current.speed: {uniform: [0, 0.5]}
  current.direction: {uniform: [-3.141592653589793, 3.141592653589793]}
# Success: the run is ok and, on every DOF, tracking RMS after settling <= 5 mm (rad) and the
# chattering index (total variation of tau per second) <= 1000 N/s.
spec: {tracking_rms_max: 0.005, chattering_max: 1000}
keep_worst: 3
