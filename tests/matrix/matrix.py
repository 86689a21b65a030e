"""The combination matrix (docs/reliability.md, "The combination matrix"): every configuration a
user can put together, as one table. tests/matrix/test_matrix.py runs every user-facing path on
every row.

A configuration is one choice per dimension below. A new feature adds its dimension (or its
values) here, and every path runs over it; a path that cannot take a configuration must refuse
it with a clear message (test_matrix.py says which paths refuse which, and checks the message).

The ocean current (none | current) is the one dimension not crossed with all the others: doubling
the 40 rows would double the matrix's time (CI runs it under ASan). It is on in half the rows,
those whose other four choices' indices sum to an odd number; every value of every other
dimension then meets both values of the current (fixing one dimension's value leaves the other
three's 2 x 2 x 2 or more combinations, half of each parity), so every pair appears.
"""

import itertools
import os
from dataclasses import dataclass
from pathlib import Path

SOURCE_DIR = Path(os.environ.get("ROVSMC_SOURCE_DIR", Path(__file__).resolve().parents[2]))
VEHICLE_DIR = SOURCE_DIR / "examples" / "vehicles"

# Vehicle: the value of the scenario's `vehicle:` key, and the number of thrusters it has.
VEHICLES = {
    "polaris": ("polaris", 5),                                             # eq. (7) shortcut
    "polaris_layout": (str(VEHICLE_DIR / "polaris_layout.yaml"), 5),       # the same as a layout
    "heavy": ("bluerov2_heavy", 8),                                        # BlueROV2 Heavy
    "vectored6": (str(VEHICLE_DIR / "bluerov2_vectored6.yaml"), 6),        # a user's 6-thruster
    "minimal4": (str(VEHICLE_DIR / "minimal4.yaml"), 4),                   # B square
}
ALLOCATIONS = ("pseudoinverse", "wls")
SAMPLINGS = {"continuous": 0, "sampled": 100}  # controllers' rate_hz [Hz]
SENSORS = {
    "ideal": None,
    # 5 mm and 0.5 deg, sampled at 50 Hz with 20 ms latency: what a USBL/DVL-aided fix gives.
    "noisy": {"noise_std": [0.005, 0.005, 0.005, 0.0087], "rate_hz": 50, "latency": 0.02,
              "seed": 7},
}
# The ocean current (docs/model.md): 0.3 m/s towards the north-east, a little down, with a
# Gauss-Markov part on x and y (T 5 s, 0.05 m/s) drawn on knots 0.05 s apart: the plant's
# current path (nu_r = nu - nu_c) and the CSV's current_x..z in every path.
CURRENTS = {
    "none": None,
    "current": "{speed: 0.3, direction: 0.8, vertical: 0.02, gauss_markov: {x: {time_constant: 5, "
               "std: 0.05}, y: {time_constant: 5, std: 0.05, seed: 4}, sample_period: 0.05}}",
}
CONTROLLERS = ("antsmc", "ntsmc", "smc")  # the paper's (what `rovsmc paper` runs)
# The other compositions (docs/baselines.md): ArduSub's PID and the paper's laws on the other
# estimators, each a controller of every row's scenario. A sampled row runs the PID at 100 Hz
# through its law.period (pid has no rate_hz), the others at rate_hz.
COMPOSITIONS = {
    "pid": "preset: pid",  # ArduSub's cascade on a Kalman filter
    "antsmc_levant": "preset: antsmc, observer: {type: levant, lipschitz: 20}",
    "smc_ideal": "preset: smc, observer: {type: ideal}",
}
# The user's own law: the example PD plugin (examples/plugin/pd_plugin.c), where ctest builds
# it; every command then gets --allow-plugin PLUGIN (test_matrix.py's cli()).
PLUGIN = os.environ.get("ROVSMC_PD_PLUGIN", "")
if PLUGIN:
    COMPOSITIONS["pd_plugin"] = f"plugin: '{PLUGIN}', parameters: {{kp: [20, 20, 20, 5]}}"
# The paper's SMC law as a plugin (examples/plugin/smc_plugin.c) on the paper's observer: in a
# continuous row evaluated in every RK4 stage (law.update continuous), in a sampled row at rate_hz.
SMC_PLUGIN = os.environ.get("ROVSMC_SMC_PLUGIN", "")
if SMC_PLUGIN:
    COMPOSITIONS["smc_plugin"] = f"preset: smc, plugin: '{SMC_PLUGIN}'"
PLUGIN_CONTROLLERS = tuple(n for n in ("pd_plugin", "smc_plugin") if n in COMPOSITIONS)
PLUGINS = [p for p in (PLUGIN, SMC_PLUGIN) if p]  # every command allows these
# Open-loop excitations (docs/identification.md): a PRBS and a chirp on tau, and a 3-2-1-1 on the
# first thruster's command, for longer than any path runs (the kernel's fault test runs 2.6 s).
OPEN_LOOPS = {
    "excite_tau": "preset: open_loop, excitation: ["
                  "{signal: prbs, channel: surge, amplitude: 2, duration: 100, low_hz: 10, "
                  "high_hz: 100, seed: 3}, "
                  "{signal: chirp, channel: yaw, amplitude: 0.2, duration: 100, low_hz: 1, "
                  "high_hz: 20}]",
    "excite_thruster": "preset: open_loop, excitation: ["
                       "{signal: 3211, thruster: 1, amplitude: 1, "
                       "duration: 100}]",
}
RUN_CONTROLLERS = CONTROLLERS + tuple(COMPOSITIONS) + tuple(OPEN_LOOPS)  # a row's controllers
DURATION = 0.2  # [s] of every run: long enough for several control periods and sensor samples


@dataclass(frozen=True)
class Configuration:
    vehicle: str
    allocation: str
    sampling: str
    sensor: str
    current: str = "none"

    @property
    def id(self):
        base = f"{self.vehicle}-{self.allocation}-{self.sampling}-{self.sensor}"
        return base if self.current == "none" else f"{base}-{self.current}"

    @property
    def thrusters(self):
        return VEHICLES[self.vehicle][1]

    @property
    def sampled(self):
        return SAMPLINGS[self.sampling] > 0

    def scenario_yaml(self, plugin=True):
        """The scenario of this configuration (the paper's, with this vehicle and choices);
        without the plugin controllers when `plugin` is false."""
        vehicle = VEHICLES[self.vehicle][0]
        lines = [
            f"# combination matrix: {self.id}",
            f"vehicle: '{vehicle}'",
            f"simulation: {{duration: {DURATION}, settling_time: 0.1}}",
            f"thrusters: {{allocation: {{method: {self.allocation}}}}}",
        ]
        sensor = SENSORS[self.sensor]
        if sensor:
            items = ", ".join(f"{k}: {v}" for k, v in sensor.items())
            lines.append(f"sensor: {{{items}}}")
        if CURRENTS[self.current]:
            lines.append(f"current: {CURRENTS[self.current]}")
        rate = SAMPLINGS[self.sampling]
        lines.append("controllers:")
        for name in CONTROLLERS:
            lines.append(f"  {name}: {{rate_hz: {rate}}}" if rate else f"  {name}: {{}}")
        for name, keys in COMPOSITIONS.items():
            if name in PLUGIN_CONTROLLERS and not plugin:
                continue
            if rate:
                keys += f", law: {{period: {1 / rate}}}" if name == "pid" else f", rate_hz: {rate}"
            elif name == "smc_plugin":
                keys += ", law: {update: continuous}"
            lines.append(f"  {name}: {{{keys}}}")
        for name, keys in OPEN_LOOPS.items():
            lines.append(f"  {name}: {{{keys}, rate_hz: {rate}}}" if rate else f"  {name}: {{{keys}}}")
        return "\n".join(lines) + "\n"


def configurations():
    """Every row of the table, in a fixed order; the current on where the other choices'
    indices sum to an odd number (the module's docstring)."""
    dimensions = (tuple(VEHICLES), ALLOCATIONS, tuple(SAMPLINGS), tuple(SENSORS))
    rows = []
    for row in itertools.product(*(range(len(d)) for d in dimensions)):
        current = tuple(CURRENTS)[sum(row) % 2]
        rows.append(Configuration(*(d[i] for d, i in zip(dimensions, row)), current))
    return rows
