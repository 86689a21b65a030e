# How strong a current can the paper's controllers hold the BlueROV2 Heavy in? The Section IV
# experiment of scenarios/bluerov2_heavy_current.yaml (eta_d = 0.1 sin(0.1 pi t), the
# disturbance d, the nominal model 0.8 x the plant, 50 s, metrics after 10 s) with the constant
# part of the current drawn: its speed uniform in [0, 0.5] m/s and the direction it flows to
# uniform in [-pi, pi] rad (from north towards east), the scenario's Gauss-Markov part off (a
# constant current: its 0.05 m/s alone moves ANTSMC's tracking RMS to 3.5 cm, so it would hide
# the speed's effect). The controller's model knows no current.
#
# Run: rovsmc study studies/current_heavy.yaml --threads 2 --out results/current_heavy
# docs/model.md ("Ocean current") has the result.
base: ../scenarios/bluerov2_heavy_current.yaml
samples: 100
seed: 1
set:
  - current.gauss_markov.x.std=0
  - current.gauss_markov.y.std=0
vary:
  current.speed: {uniform: [0, 0.5]}
  current.direction: {uniform: [-3.141592653589793, 3.141592653589793]}
# Success: the run is ok and, on every DOF, tracking RMS after settling <= 5 cm (rad): the
# vehicle stays within a few centimetres of the track (without a current ANTSMC does 2.5 mm).
# No chattering bound: NTSMC's and SMC's sgn switching already exceeds 1000 N/s on the Heavy
# without a current (docs/vehicles.md).
spec: {tracking_rms_max: 0.05}
keep_worst: 3
