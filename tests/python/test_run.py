"""simulate() against `rovsmc run`: the same numbers in every column, the same CSV bytes, the
same metrics, for the paper's three controllers and a sampled controller with a sensor."""

import math

import pytest

import rovsmc
from conftest import read_csv, read_json, run_cli, same_bits

# (controller, overrides): the paper's runs, and ANTSMC at 100 Hz behind a noisy, late sensor
# (the CSV then has the measured columns too).
CASES = [
    ("antsmc", []),
    ("ntsmc", []),
    ("smc", []),
    ("antsmc", ["controllers.antsmc.rate_hz=100", "sensor.noise_std=0.001",
                "sensor.rate_hz=500", "sensor.latency=0.004", "simulation.duration=20"]),
    # The bounded WLS allocation with the commands logged (f1_cmd..f5_cmd) and its metrics.
    ("ntsmc", ["thrusters.allocation.method=wls", "thrusters.allocation.dof_weights=[1,1,1,10]",
               "simulation.log_commands=true", "reference.amplitude=0.3",
               "simulation.duration=10", "simulation.settling_time=5"]),
]


@pytest.mark.parametrize("controller,overrides", CASES)
def test_simulate_equals_cli(tmp_path, controller, overrides):
    cli_dir = tmp_path / "cli"
    sets = [a for o in overrides for a in ("--set", o)]
    run_cli("run", "--controller", controller, "--out", cli_dir, "--quiet", *sets)
    columns, expected = read_csv(cli_dir / f"{controller}.csv")

    run = rovsmc.simulate(rovsmc.load_scenario(overrides=overrides), controller)
    assert run.status == "ok"
    assert list(run.data) == columns == run.columns
    assert len(run) == len(expected["t"])
    for name in columns:
        assert same_bits(run.data[name], expected[name]), name

    run.to_csv(tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_bytes() == (cli_dir / f"{controller}.csv").read_bytes()
    assert run.metrics == read_json(cli_dir / "metrics.json")["controllers"][controller]
    wls = "thrusters.allocation.method=wls" in overrides
    assert ("f5_cmd" in columns) == wls
    assert ("allocation_residual_rms" in run.metrics) == wls


def test_metrics_are_the_values_not_their_text_read_back():
    # The document metrics.json is written from, converted to Python directly: every number as
    # built (json.loads of the text would give the int 2 for simulated_time), non-finite as None
    # as the file's null; equal to the file's values all the same.
    scenario = rovsmc.load_scenario(overrides=["simulation.duration=2", "simulation.settling_time=1.9999"])
    run = rovsmc.simulate(scenario, "ntsmc")
    assert type(run.metrics["simulated_time"]) is float and run.metrics["simulated_time"] == 2.0
    assert type(run.metrics["tracking_rms"]["x"]) is float
    assert type(run.metrics["sampling"]["mode"]) is str
    # One settled sample: no total variation yet, NaN in Metrics, null in metrics.json.
    assert run.metrics["tau_total_variation"]["x"] is None


def test_columns_follow_the_sensor():
    ideal = rovsmc.simulate(rovsmc.load_scenario(overrides=["simulation.duration=1", "simulation.settling_time=0"]), "smc")
    noisy = rovsmc.simulate(
        rovsmc.load_scenario(overrides=["simulation.duration=1", "simulation.settling_time=0", "sensor.noise_std=0.01"]), "smc")
    assert noisy.columns[:len(ideal.columns)] == ideal.columns
    assert noisy.columns[len(ideal.columns):] == ["x_meas", "y_meas", "z_meas", "psi_meas"]


def test_log_interval_and_array_views():
    scenario = rovsmc.load_scenario(overrides=["simulation.duration=2", "simulation.settling_time=0"])
    run = rovsmc.simulate(scenario, "antsmc", log_interval=0.01)
    assert len(run) == 201
    assert run.data["t"][-1] == 2.0 and run.data["t"][1] == 0.01
    assert run.array.shape == (len(run.columns), 201)
    assert same_bits(run.array[run.columns.index("tau_x")], run.data["tau_x"])


def test_scenario_round_trip(tmp_path):
    scenario = rovsmc.load_scenario(overrides=["controllers.ntsmc.law.gain=4"])
    assert scenario.controllers == ["antsmc", "ntsmc", "smc"]
    path = tmp_path / "s.yaml"
    path.write_text(scenario.to_yaml())
    again = rovsmc.load_scenario(str(path))
    assert again.to_yaml() == scenario.to_yaml()
    assert again.path == str(path)
    assert run_cli("scenario", "--set", "controllers.ntsmc.law.gain=4").stdout == scenario.to_yaml()
    assert scenario.with_overrides(["simulation.duration=3", "simulation.settling_time=0"]).duration == 3
    assert scenario.duration == 50.0


def test_help_is_useful():
    assert "KeyboardInterrupt" in rovsmc.simulate.__doc__
    assert "metrics.json" in rovsmc.Run.metrics.__doc__
    assert "byte for byte" in rovsmc.Run.to_csv.__doc__
    assert issubclass(rovsmc.ScenarioError, ValueError)


def test_stubs_name_what_the_module_has():
    import ast
    from conftest import SOURCE_DIR
    tree = ast.parse((SOURCE_DIR / "python" / "bindings" / "rovsmc.pyi").read_text())
    public = {n for n in dir(rovsmc) if not n.startswith("_")}
    stubbed = set()
    for node in tree.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            stubbed.add(node.name)
        if isinstance(node, ast.ClassDef) and not issubclass(getattr(rovsmc, node.name),
                                                             Exception):
            members = {n.name if hasattr(n, "name") else n.target.id for n in node.body
                       if isinstance(n, (ast.FunctionDef, ast.AnnAssign))}
            runtime = {n for n in dir(getattr(rovsmc, node.name)) if not n.startswith("_")}
            assert members - {"__init__", "__len__"} == runtime, node.name
    assert stubbed == public


# --- a plugin law (docs/plugins.md): loaded only when allow_plugins names it -------------------

def test_a_plugin_law_runs_when_allowed_and_is_refused_otherwise(tmp_path):
    import os  # noqa: PLC0415

    plugin = os.environ.get("ROVSMC_PD_PLUGIN")
    if not plugin:
        pytest.skip("ROVSMC_PD_PLUGIN is not set (run through ctest)")
    text = (f"simulation: {{duration: 20, settling_time: 10}}\n"
            f"controllers: {{pd: {{plugin: '{plugin}', parameters: {{kp: [20, 20, 20, 5]}}, "
            f"rate_hz: 100}}}}\n")
    with pytest.raises(rovsmc.ScenarioError, match="--allow-plugin"):
        rovsmc.load_scenario(text=text)
    scenario = rovsmc.load_scenario(text=text, allow_plugins=[plugin])
    run = rovsmc.simulate(scenario, "pd")
    assert run.status == "ok"
    assert run.metrics["tracking_rms"]["x"] < 0.05
    # A copy (pickling, as multiprocessing does) keeps the permission.
    import pickle  # noqa: PLC0415
    again = pickle.loads(pickle.dumps(scenario))
    assert rovsmc.simulate(again, "pd").metrics == run.metrics


# --- a Python controller as the law of a run (docs/python.md, "Your own controller") ----------

class _PD:
    """The example plugin's law in Python: PD on a finite difference of the measured position,
    rotated into the body frame."""

    def __init__(self, period):
        self.period = period
        self.resets = 0

    def reset(self):
        self.resets += 1
        self.last = None

    def update(self, t, eta, eta_d, eta_d_dot, eta_d_ddot):
        assert eta.shape == eta_d.shape == eta_d_dot.shape == eta_d_ddot.shape == (4,)
        rate = [0.0] * 4 if self.last is None else [(a - b) / self.period
                                                    for a, b in zip(eta, self.last)]
        self.last = list(eta)
        kp, kd = [20, 20, 20, 5], [10, 10, 10, 2]
        f = [kp[i] * (eta_d[i] - eta[i]) + kd[i] * (eta_d_dot[i] - rate[i]) for i in range(4)]
        c, s = math.cos(eta[3]), math.sin(eta[3])
        return [c * f[0] + s * f[1], -s * f[0] + c * f[1], f[2], f[3]]


def test_a_python_controller_is_the_law_of_a_run():
    scenario = rovsmc.load_scenario(overrides=["simulation.duration=20"])
    pd = _PD(0.01)
    run = rovsmc.simulate(scenario, pd, rate_hz=100)
    assert run.status == "ok" and run.controller == "python"
    assert pd.resets == 1
    assert all(run.metrics["tracking_rms"][d] < 0.05 for d in ("x", "y", "z", "psi"))
    # The same law twice: the same bits (the run is deterministic, the law reset first).
    again = rovsmc.simulate(scenario, pd, rate_hz=100)
    assert again.metrics == run.metrics and pd.resets == 2
    # A plain function, held between updates at 100 Hz: its tau changes only every 50 steps.
    calls = []

    def hover(t, eta, eta_d, eta_d_dot, eta_d_ddot):
        calls.append(t)
        return [0.0, 0.0, 0.0, 0.0]

    held = rovsmc.simulate(scenario, hover, rate_hz=100, name="hover", log_interval=0.001)
    assert held.controller == "hover" and len(calls) == 2001  # t = 0, 0.01, ..., 20
    assert calls[:3] == [0.0, 0.01, 0.02]


def test_a_python_controllers_errors_are_raised_and_its_nan_is_a_fault():
    scenario = rovsmc.load_scenario(overrides=["simulation.duration=2",
                                               "simulation.settling_time=1"])

    def boom(t, *rest):
        if t >= 0.5:
            raise RuntimeError("boom at %.2f" % t)
        return [0, 0, 0, 0]

    with pytest.raises(RuntimeError, match="boom at 0.50"):
        rovsmc.simulate(scenario, boom, rate_hz=100)
    with pytest.raises(ValueError, match="returns tau, 4 numbers"):
        rovsmc.simulate(scenario, lambda *a: [1, 2, 3], rate_hz=100)
    with pytest.raises(TypeError, match="neither a name, a callable"):
        rovsmc.simulate(scenario, 42)
    with pytest.raises(rovsmc.ScenarioError, match="rate_hz"):
        rovsmc.simulate(scenario, boom, rate_hz=333)
    with pytest.raises(ValueError, match="another name="):
        rovsmc.simulate(scenario, boom, name="antsmc")
    with pytest.raises(ValueError, match="rate_hz is for a Python controller"):
        rovsmc.simulate(scenario, "antsmc", rate_hz=100)

    def nan(t, *rest):
        return [float("nan") if t >= 1.0 else 0.0, 0, 0, 0]

    with pytest.raises(rovsmc.SimulationDiverged) as fault:
        rovsmc.simulate(scenario, nan, rate_hz=100)
    assert fault.value.state == "controller output"
    assert fault.value.time == pytest.approx(1.0)
    run = rovsmc.simulate(scenario, nan, rate_hz=100, check=False)
    assert run.status == "diverged"
