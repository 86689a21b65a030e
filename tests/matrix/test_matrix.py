"""The combination matrix: every user-facing path on every configuration of tests/matrix/matrix.py
(vehicle x allocation x sampling x sensor, the ocean current on in half the rows), each output
checked for shape and consistency.

Paths: `rovsmc run`, `rovsmc paper --no-plots`, `rovsmc study` (2 samples, threads 1 and 2, the
same bytes), `rovsmc tune` (2 evaluations), `rovsmc vehicle --json`, the C++ kernel and the C API
(tests/matrix/matrix_probe.cpp), and the Python module's simulate (also of a Python controller
in a law.type external slot), study and Controller. Each test
function is one path; ctest runs each as its own entry (matrix_PATH, label matrix).

Environment (set by ctest): ROVSMC_CLI, ROVSMC_MATRIX_PROBE, ROVSMC_SOURCE_DIR, and PYTHONPATH
with the built module for the Python paths.
"""

import json
import math
import os
import subprocess
from pathlib import Path

import pytest

from matrix import (COMPOSITIONS, CONTROLLERS, DURATION, OPEN_LOOPS, PLUGIN, PLUGIN_CONTROLLERS,
                    PLUGINS, RUN_CONTROLLERS, SAMPLINGS, VEHICLES, configurations)

# A row's scenario may name the example plugins: every command and load allows them.
ALLOW = [arg for path in PLUGINS for arg in ("--allow-plugin", path)]
ALLOW_PY = list(PLUGINS)

CONFIGURATIONS = configurations()
IDS = [c.id for c in CONFIGURATIONS]


# --- helpers ----------------------------------------------------------------------------------

def cli(*args, expect=0):
    path = os.environ.get("ROVSMC_CLI")
    if not path:
        pytest.skip("ROVSMC_CLI is not set (run the matrix through ctest)")
    result = subprocess.run([path, *map(str, args), *ALLOW], capture_output=True, text=True,
                            stdin=subprocess.DEVNULL)
    if result.returncode != expect:
        raise AssertionError(f"rovsmc {' '.join(map(str, args))}: exit {result.returncode}, "
                             f"expected {expect}\n{result.stdout}\n{result.stderr}")
    return result


def write_scenario(config, directory, plugin=True):
    path = Path(directory) / "scenario.yaml"
    path.write_text(config.scenario_yaml(plugin))
    return path


def read_csv_rows(path):
    """(header, rows as lists of texts); every row must have the header's columns."""
    lines = Path(path).read_text().splitlines()
    assert lines, f"{path} is empty"
    header = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:]]
    assert rows, f"{path} has no rows"
    for number, row in enumerate(rows, start=2):
        assert len(row) == len(header), (
            f"{path}:{number}: {len(row)} values, the header has {len(header)} columns")
    return header, rows


def thruster_columns(header, prefix="u"):
    return [c for c in header if c.startswith(prefix) and c[len(prefix):].isdigit()]


def check_run_csv(path, thrusters):
    header, rows = read_csv_rows(path)
    assert thruster_columns(header) == [f"u{i + 1}" for i in range(thrusters)], header
    for row in rows:
        for text in row:
            assert math.isfinite(float(text)), f"{path}: non-finite value {text}"
    return header, rows


DOF_KEYS = ({"x", "y", "z", "psi"}, {"u", "v", "w", "r"})


def check_metrics_entry(entry, thrusters, where):
    """A run's metrics: status ok; every map is per DOF or per thruster (u1..uN, the CSV's
    columns, in the layout's order); at least one per-thruster metric."""
    names = [f"u{i + 1}" for i in range(thrusters)]
    assert entry.get("status") == "ok", f"{where}: status {entry.get('status')}"
    per_thruster = []
    for key, value in entry.items():
        if not isinstance(value, dict) or key == "sampling":
            continue
        if set(value) in DOF_KEYS:
            continue
        assert list(value) == names, f"{where}: {key} has keys {list(value)}, thrusters {names}"
        per_thruster.append(key)
    assert per_thruster, f"{where}: no per-thruster metric"
    return per_thruster


def metrics_runs(document):
    return document["controllers"]


# --- the CLI paths ----------------------------------------------------------------------------

@pytest.mark.parametrize("config", CONFIGURATIONS, ids=IDS)
def test_run(config, tmp_path):
    scenario = write_scenario(config, tmp_path)
    cli("run", "--scenario", scenario, "--out", tmp_path / "out", "-q")
    document = json.loads((tmp_path / "out" / "metrics.json").read_text())
    runs = metrics_runs(document)
    assert sorted(runs) == sorted(RUN_CONTROLLERS)
    for name in RUN_CONTROLLERS:
        header, rows = check_run_csv(tmp_path / "out" / f"{name}.csv", config.thrusters)
        assert float(rows[-1][0]) == pytest.approx(DURATION)
        check_metrics_entry(runs[name], config.thrusters, f"metrics.json {name}")


@pytest.mark.parametrize("config", CONFIGURATIONS, ids=IDS)
def test_paper(config, tmp_path):
    scenario = write_scenario(config, tmp_path)
    cli("paper", "--scenario", scenario, "--out", tmp_path / "paper", "--no-plots", "-q")
    runs = metrics_runs(json.loads((tmp_path / "paper" / "metrics.json").read_text()))
    names = [n + suffix for suffix in ("", "_bl") for n in CONTROLLERS]
    assert sorted(runs) == sorted(names)
    for name in names:
        check_run_csv(tmp_path / "paper" / "data" / f"{name}.csv", config.thrusters)
        check_metrics_entry(runs[name], config.thrusters, f"metrics.json {name}")
    assert not (tmp_path / "paper" / "figures").exists()


def study_file(config, directory, extra="", samples=2):
    scenario = write_scenario(config, directory)
    path = Path(directory) / "study.yaml"
    path.write_text(f"base: {scenario.name}\nsamples: {samples}\nseed: 3\n"
                    "vary:\n  vehicle.mass: {scale_uniform: [0.9, 1.1]}\n"
                    "  disturbance.amplitude: {uniform: [0, 0.2]}\n" + extra)
    return path


def check_no_warning_but_sanity(stderr):
    """Nothing on stderr but the physical sanity warnings of a vehicle (scenario_sanity.cpp:
    'rovsmc: warning: FILE:LINE:COL: key: ...'); in particular no 'figures skipped'."""
    for line in stderr.splitlines():
        assert line.startswith("rovsmc: warning: ") and ".yaml:" in line and \
            "figures" not in line, stderr


def check_study_outputs(directory, thrusters, figures, samples=2):
    header, rows = read_csv_rows(directory / "runs.csv")
    assert len(rows) == samples * len(RUN_CONTROLLERS)
    status = header.index("status")
    assert all(row[status] == "ok" for row in rows), rows
    summary = json.loads((directory / "summary.json").read_text())
    assert summary, "summary.json is empty"
    assert (directory / "summary.md").read_text().strip()
    if figures:
        pngs = sorted((directory / "figures").glob("*.png"))
        assert pngs, "no study figure"
        for png in pngs:
            assert png.stat().st_size > 1000, png
    return header, rows


@pytest.mark.parametrize("config", CONFIGURATIONS, ids=IDS)
def test_study(config, tmp_path):
    study = study_file(config, tmp_path)
    one = cli("study", study, "--threads", 1, "--out", tmp_path / "t1", "--no-plots", "-q")
    two = cli("study", study, "--threads", 2, "--out", tmp_path / "t2", "-q")
    check_no_warning_but_sanity(one.stderr + two.stderr)
    check_study_outputs(tmp_path / "t1", config.thrusters, figures=False)
    check_study_outputs(tmp_path / "t2", config.thrusters, figures=True)
    assert (tmp_path / "t1" / "runs.csv").read_bytes() == (tmp_path / "t2" / "runs.csv").read_bytes()
    assert (tmp_path / "t1" / "summary.json").read_bytes() == \
        (tmp_path / "t2" / "summary.json").read_bytes()


MIXED = [c for c in CONFIGURATIONS if c.vehicle == "polaris"]


def mixed_study_file(config, directory):
    """A sweep over every vehicle of the table (4 to 8 thrusters) on this configuration."""
    vehicles = ", ".join(f"'{VEHICLES[v][0]}'" for v in VEHICLES)
    return study_file(config, directory, f"sweep:\n  vehicle: {{values: [{vehicles}]}}\n",
                      samples=1)


@pytest.mark.parametrize("config", MIXED, ids=[c.id.replace("polaris", "mixed") for c in MIXED])
def test_study_mixed_vehicles(config, tmp_path):
    study = mixed_study_file(config, tmp_path)
    one = cli("study", study, "--threads", 1, "--out", tmp_path / "t1", "--no-plots", "-q")
    two = cli("study", study, "--threads", 2, "--out", tmp_path / "t2", "-q")
    check_no_warning_but_sanity(one.stderr + two.stderr)
    largest = max(n for _, n in VEHICLES.values())
    header, rows = check_study_outputs(tmp_path / "t2", largest, figures=True,
                                       samples=len(VEHICLES))
    assert (tmp_path / "t1" / "runs.csv").read_bytes() == (tmp_path / "t2" / "runs.csv").read_bytes()
    columns = [f"thrust_total_variation_u{i + 1}" for i in range(largest)]
    assert [c for c in header if c.startswith("thrust_total_variation_")] == columns
    sidecar = json.loads((tmp_path / "t2" / "thrusters.json").read_text())
    assert sidecar["thruster_columns"] == largest
    names = {entry["value"]: entry["thrusters"] for entry in sidecar["values"]}
    vehicle = header.index("vehicle")
    for row in rows:
        n = len(names[row[vehicle]])
        assert n == dict(VEHICLES.values())[row[vehicle]]
        values = [row[header.index(c)] for c in columns]
        assert all(v != "" for v in values[:n]) and all(v == "" for v in values[n:]), row


@pytest.mark.parametrize("config", CONFIGURATIONS, ids=IDS)
def test_tune(config, tmp_path):
    scenario = write_scenario(config, tmp_path)
    tuning = tmp_path / "tuning.yaml"
    tuning.write_text(
        f"base: {scenario.name}\ncontroller: ntsmc\n"
        "tune:\n  controllers.ntsmc.law.gain: {min: 1, max: 5, scale: log}\n"
        "samples: {count: 2, seed: 1, vary: {vehicle.mass: {scale_uniform: [0.9, 1.1]}}}\n"
        "objective: {metric: tracking_rms.max}\n"
        # a per-thruster metric, reduced over the layout's N thrusters
        "constraints:\n  - {metric: thrust_total_variation.max, max: 1e9}\n"
        "optimizer: {algorithm: bobyqa, max_evaluations: 2}\n")
    out = tmp_path / "tuned"
    cli("tune", tuning, "--out", out, "--threads", 2, "--no-plots", "-q")
    header, rows = read_csv_rows(out / "history.csv")
    assert len(rows) == 2
    summary = json.loads((out / "summary.json").read_text())
    assert summary
    # tuned.yaml runs as a scenario, on the same vehicle.
    cli("run", "--scenario", out / "tuned.yaml", "--controller", "ntsmc", "--out",
        tmp_path / "rerun", "-q")
    check_run_csv(tmp_path / "rerun" / "ntsmc.csv", config.thrusters)


@pytest.mark.parametrize("config", CONFIGURATIONS, ids=IDS)
def test_vehicle(config, tmp_path):
    scenario = write_scenario(config, tmp_path)
    report = json.loads(cli("vehicle", "--scenario", scenario, "--json").stdout)
    n = config.thrusters
    assert len(report["thrusters"]) == n
    assert len(report["allocation_matrix"]) == 4
    assert all(len(row) == n for row in report["allocation_matrix"])
    assert len(report["allocation_pseudoinverse"]) == n
    assert report["rank"] == 4
    text = cli("vehicle", "--scenario", scenario).stdout
    for thruster in report["thrusters"]:
        assert thruster["name"] in text


# --- the kernel and the C API -----------------------------------------------------------------

@pytest.mark.parametrize("config", CONFIGURATIONS, ids=IDS)
def test_kernel_and_c_api(config, tmp_path):
    probe = os.environ.get("ROVSMC_MATRIX_PROBE")
    if not probe:
        pytest.skip("ROVSMC_MATRIX_PROBE is not set (run the matrix through ctest)")
    if PLUGIN:
        # The probe (the kernel's loader and the C API) allows no plugin: a scenario naming one
        # is refused as a whole, saying how to allow it.
        result = subprocess.run([probe, write_scenario(config, tmp_path), "antsmc", "40"],
                                capture_output=True, text=True)
        assert result.returncode != 0 and "--allow-plugin" in result.stderr, result.stderr
    scenario = write_scenario(config, tmp_path, plugin=False)
    for name in (n for n in RUN_CONTROLLERS if n not in PLUGIN_CONTROLLERS):
        result = subprocess.run([probe, scenario, name, "40"], capture_output=True, text=True)
        assert result.returncode == 0, result.stderr
        report = json.loads(result.stdout)
        if name in COMPOSITIONS:
            # The kernel runs the paper's composition only: both paths refuse the others.
            refused = report["refused"]
            assert "law.type" in refused["cpp"] and "law.type" in refused["c"], refused
            assert refused["c_status"] != 0
            continue
        if not config.sampled:
            # A continuous controller has no control period: both paths refuse it, saying so.
            refused = report["refused"]
            assert "rate_hz" in refused["cpp"] and "rate_hz" in refused["c"], refused
            assert refused["c_status"] != 0
            continue
        assert report["thrusters"] == report["c_thrusters"] == config.thrusters
        assert len(report["names"]) == config.thrusters
        assert report["finite"] and report["within_limits"] and report["nonzero"], report
        assert report["c_equals_cpp"], report
        # One NaN, +inf or -inf in each input in turn (matrix_probe.cpp): never a non-finite or
        # out-of-limits command, and finite non-zero commands on the update after each.
        result = subprocess.run([probe, scenario, name, "260", "faults"], capture_output=True,
                                text=True)
        assert result.returncode == 0, result.stderr
        report = json.loads(result.stdout)
        assert report["faults"] == 51, report
        assert report["finite"] and report["within_limits"] and report["recovered"], report
        assert report["c_equals_cpp"], report


# --- the Python module --------------------------------------------------------------------------

def rovsmc_module():
    try:
        import rovsmc  # noqa: PLC0415
    except ImportError:
        pytest.skip("the Python module is not built (ROVSMC_PYTHON=OFF)")
    return rovsmc


@pytest.mark.parametrize("config", CONFIGURATIONS, ids=IDS)
def test_python_simulate(config, tmp_path):
    rovsmc = rovsmc_module()
    scenario_path = write_scenario(config, tmp_path)
    scenario = rovsmc.load_scenario(str(scenario_path), allow_plugins=ALLOW_PY)
    cli("run", "--scenario", scenario_path, "--out", tmp_path / "cli", "-q")
    for name in RUN_CONTROLLERS:
        run = rovsmc.simulate(scenario, name)
        assert run.status == "ok"
        assert thruster_columns(run.columns) == [f"u{i + 1}" for i in range(config.thrusters)]
        assert all(len(run.data[c]) == len(run) for c in run.columns)
        check_metrics_entry(run.metrics, config.thrusters, f"Run.metrics {name}")
        run.to_csv(tmp_path / f"{name}.csv")
        assert (tmp_path / f"{name}.csv").read_bytes() == \
            (tmp_path / "cli" / f"{name}.csv").read_bytes()
    # A Python controller in the row's law slot (law.type external; the CLI has no host for it):
    # a PD made by the factory from the slot's parameters, on the row's vehicle and sampling.
    rate = SAMPLINGS[config.sampling]
    slot = tmp_path / "external.yaml"
    slot.write_text(config.scenario_yaml(plugin=False) +
                    "  pd_external: {law: {type: external}, parameters: {kp: 20, kd: 10}" +
                    (f", rate_hz: {rate}}}\n" if rate else "}\n"))
    made = []

    def factory(parameters):
        made.append(parameters)
        kp, kd = parameters["kp"], parameters["kd"]
        return lambda t, eta, eta_d, eta_d_dot, _: list(kp * (eta_d - eta) + kd * eta_d_dot)

    external = rovsmc.load_scenario(str(slot))
    run = rovsmc.simulate(external, factory, name="pd_external")
    assert made == [{"kp": 20.0, "kd": 10.0}]
    assert run.status == "ok" and run.controller == "pd_external"
    assert thruster_columns(run.columns) == [f"u{i + 1}" for i in range(config.thrusters)]
    check_metrics_entry(run.metrics, config.thrusters, "Run.metrics pd_external")
    with pytest.raises(rovsmc.ScenarioError, match="law.type external: the controller kernel"):
        rovsmc.Controller(external, "pd_external")


@pytest.mark.parametrize("config", CONFIGURATIONS, ids=IDS)
def test_python_study(config, tmp_path):
    rovsmc = rovsmc_module()
    study = study_file(config, tmp_path)
    cli("study", study, "--threads", 2, "--out", tmp_path / "cli", "--no-plots", "-q")
    result = rovsmc.study(str(study), threads=2, allow_plugins=ALLOW_PY)
    assert len(result) == 2 * len(RUN_CONTROLLERS)
    lengths = {len(column) for column in result.runs.values()}
    assert lengths == {len(result)}
    result.to_csv(tmp_path / "py_runs.csv")
    assert (tmp_path / "py_runs.csv").read_bytes() == (tmp_path / "cli" / "runs.csv").read_bytes()


@pytest.mark.parametrize("config", MIXED, ids=[c.id.replace("polaris", "mixed") for c in MIXED])
def test_python_study_mixed_vehicles(config, tmp_path):
    rovsmc = rovsmc_module()
    study = mixed_study_file(config, tmp_path)
    cli("study", study, "--threads", 2, "--out", tmp_path / "cli", "--no-plots", "-q")
    result = rovsmc.study(str(study), threads=2, allow_plugins=ALLOW_PY)
    assert len(result) == len(VEHICLES) * len(RUN_CONTROLLERS)
    result.to_csv(tmp_path / "py_runs.csv")
    assert (tmp_path / "py_runs.csv").read_bytes() == (tmp_path / "cli" / "runs.csv").read_bytes()


@pytest.mark.parametrize("config", CONFIGURATIONS, ids=IDS)
def test_python_controller(config, tmp_path):
    rovsmc = rovsmc_module()
    scenario = rovsmc.load_scenario(str(write_scenario(config, tmp_path)), allow_plugins=ALLOW_PY)
    for name in COMPOSITIONS:  # the kernel runs the paper's composition only
        with pytest.raises(rovsmc.ScenarioError, match="law.type"):
            rovsmc.Controller(scenario, name)
    for name in CONTROLLERS + tuple(OPEN_LOOPS):
        controller = rovsmc.Controller(scenario, name)
        # A sampled controller runs at its rate_hz; a continuous one at the kernel's default
        # 100 Hz (docs/python.md).
        assert controller.period == pytest.approx(1 / (SAMPLINGS[config.sampling] or 100))
        assert controller.thrusters == config.thrusters
        assert controller.allocation_matrix.shape == (4, config.thrusters)
        controller.reset()
        commands = []
        for k in range(20):
            t = k * controller.period
            y = [-0.2 * math.exp(-2 * t)] * 4
            command, eta_hat, nu_hat = controller.update(t, y, [0] * 4, [0] * 4, [0] * 4)
            assert command.shape == (config.thrusters,)
            assert eta_hat.shape == nu_hat.shape == (4,)
            assert all(math.isfinite(f) for f in command)
            assert controller.last["status"] == ()
            commands.append(command)
        assert any(abs(f) > 0 for c in commands for f in c)
        # One NaN in the reference: a finite command, the fault named, and the next update
        # (finite inputs) clean and non-zero (docs/kernel.md, "Bad inputs").
        t = 20 * controller.period
        command, _, _ = controller.update(t, [0] * 4, [math.nan, 0, 0, 0], [0] * 4, [0] * 4)
        assert all(math.isfinite(f) for f in command)
        assert "reference_held" in controller.last["status"]
        command, _, _ = controller.update(t + controller.period, [0.01] * 4, [0] * 4, [0] * 4,
                                          [0] * 4)
        assert controller.last["status"] == ()
        assert all(math.isfinite(f) for f in command) and any(f != 0 for f in command)


@pytest.mark.parametrize("config", CONFIGURATIONS, ids=IDS)
def test_python_plant(config, tmp_path):
    """rovsmc.Plant with the Controller in a Python loop (examples/python/hil_loop.py): N thrusts,
    a finite state, bad commands refused; with the ideal sensor and a sampled controller, the
    loop is simulate()'s run (the plant sees the true eta, so a noisy sensor differs)."""
    rovsmc = rovsmc_module()
    scenario = rovsmc.load_scenario(str(write_scenario(config, tmp_path)), allow_plugins=ALLOW_PY)
    plant = rovsmc.Plant(scenario)
    controller = rovsmc.Controller(scenario, "antsmc")
    assert scenario.B.shape == (4, config.thrusters)
    periods = round(DURATION / controller.period)
    for _ in range(periods):
        t = plant.time
        command, _, _ = controller.update(t, plant.eta, *scenario.reference(t))
        plant.step(controller.period, command)
        assert plant.thrust.shape == (config.thrusters,)
        assert all(math.isfinite(v) for v in list(plant.eta) + list(plant.nu))
    assert plant.time == pytest.approx(DURATION)
    with pytest.raises(ValueError):
        plant.step(controller.period, [0.0] * (config.thrusters + 1))
    with pytest.raises(ValueError):
        plant.step(controller.period, [math.nan] * config.thrusters)
    if config.sampled and config.sensor == "ideal":
        run = rovsmc.simulate(scenario, "antsmc")
        for i, name in enumerate(("x", "y", "z", "psi")):
            assert run.data[name][-1] == plant.eta[i], name
