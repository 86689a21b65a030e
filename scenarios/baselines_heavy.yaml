# The baselines beside the paper's controllers on the BlueROV2 Heavy (docs/baselines.md): the
# Section IV experiment of scenarios/bluerov2_heavy.yaml (eta_d = 0.1 sin(0.1 pi t) on every DOF,
# d = 0.1 sin(0.2 pi t), the nominal model 0.8 x the plant, from the paper's initial values), run
# by every composition of an estimator and a law that docs/baselines.md compares:
#
#   rovsmc run --scenario scenarios/baselines_heavy.yaml --out out/baselines_heavy
#
# The paper's three (sliding_mode observer + tsm law, the Heavy's gains of
# scenarios/bluerov2_heavy.yaml), ArduSub's PID with its Sub defaults at 400 Hz on each
# estimator, and ANTSMC's law on the other estimators. Levant's L bounds |y''| per DOF: the
# Heavy's yaw accelerates far more than it translates (a fifth of POLARIS's yaw inertia).

vehicle: bluerov2_heavy

controllers:
  antsmc:                    # ASMO + ANTSMC (the Heavy's yaw gains)
    law:
      k1: [1, 1, 1, 5]
      k2: [1, 1, 1, 5]
  ntsmc: {}                  # SMO + NTSMC
  smc: {}                    # SMO + SMC
  pid: {}                    # ArduSub's PID on a Kalman filter (preset: pid)
  pid_asmo:                  # ArduSub's PID on the paper's ASMO
    preset: antsmc
    law: {type: pid}
  pid_levant:                # ... on Levant's differentiator
    preset: pid
    observer: {type: levant, lipschitz: [2, 2, 2, 20]}
  pid_ideal:                 # ... on the true velocity: the PID's upper bound
    preset: pid
    observer: {type: ideal}
  antsmc_kalman:             # ANTSMC's law on a Kalman filter, updated every plant step
    preset: antsmc
    observer: {type: kalman}
    law: {k1: [1, 1, 1, 5], k2: [1, 1, 1, 5]}
  antsmc_levant:             # ... on Levant's differentiator
    preset: antsmc
    observer: {type: levant, lipschitz: [2, 2, 2, 20]}
    law: {k1: [1, 1, 1, 5], k2: [1, 1, 1, 5]}
  antsmc_ideal:              # ... on the true velocity
    preset: antsmc
    observer: {type: ideal}
    law: {k1: [1, 1, 1, 5], k2: [1, 1, 1, 5]}
