vehicle:
  mass: 6
  added_mass: {X_udot: -3, Y_vdot: -4, Z_wdot: -6, N_rdot: -1.5}
thrusters: {saturate: false, angle_deg: 45}
initial: {eta: [0.1, -0.1, 0, 0.2], nu_hat: 0}
controllers:
  smc:
    observer: {gamma2: {adaptive: true, rate: 9, leakage: 0.05, initial: 1}}
    law: {gain: {adaptive: true, rate: 2, leakage: 0.1}}
