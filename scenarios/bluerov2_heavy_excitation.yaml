# An identification manoeuvre for the BlueROV2 Heavy (vehicles/bluerov2_heavy.yaml), open loop:
# each DOF excited in turn with a different waveform (docs/identification.md, "Excitation
# signals"), to simulate before running it in the tank: the figures show the motion, the report
# how often a thruster saturates.
#
#   rovsmc run --scenario scenarios/bluerov2_heavy_excitation.yaml --out out/excitation
#
#   0-14 s   surge: a 3-2-1-1 doublet of 25 N (2-s units), the classic of flight testing
#   16-36 s  sway: a PRBS of 20 N, 3 dB down at 1 Hz, repeating no sooner than 20 s
#   38-58 s  heave: a linear chirp of 20 N from 0.05 to 1 Hz
#   60-80 s  yaw: a Schroeder multisine of 1 N m RMS-equivalent, 8 sines from 0.05 to 1 Hz
#
# No disturbance, no reference: only the excitation moves the vehicle (the Heavy is about 1 N
# heavier than the water it displaces, so it also sinks slowly throughout).

vehicle: bluerov2_heavy
simulation: {duration: 82, settling_time: 0}
disturbance: {amplitude: 0}
reference: {amplitude: 0}
initial: {eta: 0, nu: 0, eta_hat: 0, nu_hat: 0}

controllers:
  excite:
    preset: open_loop
    excitation:
      - {signal: 3211, channel: surge, amplitude: 25, start_time: 0, duration: 14}
      - {signal: prbs, channel: sway, amplitude: 20, start_time: 16, duration: 20,
         low_hz: 0.05, high_hz: 1, seed: 1}
      - {signal: chirp, channel: heave, amplitude: 20, start_time: 38, duration: 20,
         low_hz: 0.05, high_hz: 1}
      - {signal: multisine, channel: yaw, amplitude: 1, start_time: 60, duration: 20,
         low_hz: 0.05, high_hz: 1, components: 8}
