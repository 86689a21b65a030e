"""simulate() against `rovsmc run`: the same numbers in every column, the same CSV bytes, the
same metrics, for the paper's three controllers and a sampled controller with a sensor."""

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
