# ArduSub's PID beside the paper's controllers on POLARIS (docs/baselines.md, "ArduSub's PID on
# POLARIS, tuned"): the Section IV experiment of scenarios/paper.yaml (this file takes every key
# but `controllers` from the built-in paper scenario: eta_d = 0.1 sin(0.1 pi t) on every DOF,
# d = 0.1 sin(0.2 pi t), the nominal model 0.8 x Table I, from eta = -0.2, 50 s, the ideal
# sensor), with
#
# - the paper's three (antsmc, ntsmc, smc, Table II);
# - pid: ArduSub's PID with its Sub defaults on a Kalman filter (preset: pid), which does not
#   hold POLARIS: 1 g of acceleration demand is full thrust, and POLARIS's 1.6-N thrusters on
#   5.1 kg give a small fraction of the loop gain the Sub defaults assume;
# - pid_tuned: the same composition with the gains tuned by tunings/polaris_pid.yaml
#   (`rovsmc tune`), copied from its tuned.yaml (every other key the Sub default).
#
#   rovsmc run --scenario scenarios/polaris_pid.yaml --out out/polaris_pid

controllers:
  antsmc: {}
  ntsmc: {}
  smc: {}
  pid: {}
  pid_tuned:
    preset: pid
    law:
      position_xy_p: 3.7424358
      velocity_xy_p: 100
      velocity_xy_i: 0.05
      position_z_p: 9.4617942
      velocity_z_p: 13.306657
      acceleration_z_p: 1.3972509
      acceleration_z_i: 0.20031183
      angle_yaw_p: 7.6902936
      rate_yaw_p: 18
      rate_yaw_i: 0.037734588
