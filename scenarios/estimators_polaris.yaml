# The paper's ANTSMC law on each estimator, on POLARIS (docs/baselines.md, "Estimators under
# sensor noise"): the Section IV experiment of scenarios/paper.yaml (every key but
# `controllers` from the built-in paper scenario), the law's gains of Table II on
#
# - antsmc: the paper's ASMO (observer.type sliding_mode, adaptive gamma2, eq. 36);
# - antsmc_levant: Levant's differentiator with L = 1 m/s^2 (rad/s^2) per DOF, the default of
#   docs/estimators.md: a margin of 5.6 over the largest |eta''| of the paper's ANTSMC run
#   (0.18, 0.13, 0.09, 0.11 for x, y, z, psi, the initial transient included; exactness needs
#   lambda0 L > sup |y''|, and the noise error grows as (L eps)^(1/2), so L is kept small);
# - antsmc_kalman_r01, _r1, _r5: the Kalman filter on the nominal model with measurement_std
#   0.1 mm, 1 mm, 5 mm (mrad): set to the sensor noise of studies/estimators_noise.yaml's three
#   levels (0, 1, 5 mm; R must be > 0, so a tenth of the smallest nonzero level for none);
# - antsmc_ideal: the true velocity, the upper bound.
#
# Every estimator but the paper's is stepped at every plant step (no rate_hz).
#
#   rovsmc run --scenario scenarios/estimators_polaris.yaml --out out/estimators_polaris

controllers:
  antsmc: {}
  antsmc_levant:
    preset: antsmc
    observer: {type: levant, lipschitz: 1}
  antsmc_kalman_r01:
    preset: antsmc
    observer: {type: kalman, measurement_std: 0.0001}
  antsmc_kalman_r1:
    preset: antsmc
    observer: {type: kalman, measurement_std: 0.001}
  antsmc_kalman_r5:
    preset: antsmc
    observer: {type: kalman, measurement_std: 0.005}
  antsmc_ideal:
    preset: antsmc
    observer: {type: ideal}
