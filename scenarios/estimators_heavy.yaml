# The paper's ANTSMC law (the Heavy's gains of scenarios/bluerov2_heavy.yaml) on each estimator,
# on the BlueROV2 Heavy (docs/baselines.md, "Estimators under sensor noise"): the Section IV
# experiment of scenarios/bluerov2_heavy.yaml (eta_d = 0.1 sin(0.1 pi t), d = 0.1 sin(0.2 pi t),
# the nominal model 0.8 x the plant, from eta = -0.2, 50 s), the estimators of
# scenarios/estimators_polaris.yaml but Levant's L:
#
# - antsmc_levant: L = 2, 2, 2, 20 m/s^2 (rad/s^2), those of scenarios/baselines_heavy.yaml: the
#   largest |eta''| of this scenario's antsmc run is 0.74, 0.71, 0.68, 2.5 (x, y, z, psi, the
#   initial transient included; from its CSV, J(psi) nu differenced), so margins of 2.7 to 8;
#   the Heavy's yaw accelerates far more than it translates.
#
# Every estimator but the paper's is stepped at every plant step (no rate_hz).
#
#   rovsmc run --scenario scenarios/estimators_heavy.yaml --out out/estimators_heavy

vehicle: bluerov2_heavy

controllers:
  antsmc:
    law: {k1: [1, 1, 1, 5], k2: [1, 1, 1, 5]}
  antsmc_levant:
    preset: antsmc
    observer: {type: levant, lipschitz: [2, 2, 2, 20]}
    law: {k1: [1, 1, 1, 5], k2: [1, 1, 1, 5]}
  antsmc_kalman_r01:
    preset: antsmc
    observer: {type: kalman, measurement_std: 0.0001}
    law: {k1: [1, 1, 1, 5], k2: [1, 1, 1, 5]}
  antsmc_kalman_r1:
    preset: antsmc
    observer: {type: kalman, measurement_std: 0.001}
    law: {k1: [1, 1, 1, 5], k2: [1, 1, 1, 5]}
  antsmc_kalman_r5:
    preset: antsmc
    observer: {type: kalman, measurement_std: 0.005}
    law: {k1: [1, 1, 1, 5], k2: [1, 1, 1, 5]}
  antsmc_ideal:
    preset: antsmc
    observer: {type: ideal}
    law: {k1: [1, 1, 1, 5], k2: [1, 1, 1, 5]}
