"""rovsmc.Plant is the simulation's plant: a hardware-in-the-loop loop of Plant and Controller
gives `simulate`'s sampled run bit for bit; the plant alone obeys its physics (steady speed of
the damping balance, first-order thrust lag, limits); bad input is refused. And the scenario's
accessors (reference, disturbance, vehicle, thrusters, B, pickling, text=), __version__, reprs."""

import copy
import json
import math
import pickle
import re

import numpy as np
import pytest

import rovsmc
from conftest import SOURCE_DIR, run_cli, same_bits

HEAVY = SOURCE_DIR / "scenarios" / "bluerov2_heavy.yaml"
VECTORED6 = SOURCE_DIR / "examples" / "vehicles" / "bluerov2_vectored6_scenario.yaml"
CURRENT = SOURCE_DIR / "scenarios" / "bluerov2_heavy_current.yaml"  # an ocean current
VEHICLE_SCENARIOS = [None, HEAVY, VECTORED6]  # None: the built-in paper scenario


def load(path, overrides=()):
    return rovsmc.load_scenario(None if path is None else str(path), list(overrides))


def hil_loop(scenario, controller_name, rate_hz, seconds):
    """Controller + Plant from Python, at the scenario's grid times; one row per period."""
    controller = rovsmc.Controller(scenario, controller_name, rate_hz=rate_hz)
    plant = rovsmc.Plant(scenario)
    rows = []
    for _ in range(round(seconds / controller.period)):
        t = plant.time
        command, eta_hat, nu_hat = controller.update(t, plant.eta, *scenario.reference(t))
        rows.append((t, plant.eta, plant.nu, plant.thrust, eta_hat, nu_hat))
        plant.step(controller.period, command)
    rows.append((plant.time, plant.eta, plant.nu, plant.thrust, None, None))
    return rows


# --- the Plant is simulate()'s plant -----------------------------------------------------------

@pytest.mark.parametrize("path,rate,seconds", [(None, 100.0, 50.0), (None, 50.0, 10.0),
                                               (HEAVY, 100.0, 5.0), (VECTORED6, 50.0, 5.0),
                                               (CURRENT, 100.0, 5.0)])
def test_hil_loop_is_the_sampled_simulation_bit_for_bit(path, rate, seconds):
    scenario = load(path)
    rows = hil_loop(scenario, "antsmc", rate, seconds)
    sampled = scenario.with_overrides([f"controllers.antsmc.rate_hz={rate:g}",
                                       "simulation.settling_time=0",
                                       f"simulation.duration={seconds:g}"])
    run = rovsmc.simulate(sampled, "antsmc", log_interval=1.0 / rate)
    assert len(run) == len(rows)
    n = len(scenario.thrusters)
    for i, (t, eta, nu, thrust, eta_hat, nu_hat) in enumerate(rows):
        assert run.data["t"][i] == t
        assert same_bits([run.data[c][i] for c in ("x", "y", "z", "psi")], eta), (i, t)
        assert same_bits([run.data[c][i] for c in ("u", "v", "w", "r")], nu), (i, t)
        assert same_bits([run.data[f"u{j + 1}"][i] for j in range(n)], thrust), (i, t)
        if eta_hat is not None:  # the kernel's estimate at t, logged with the state at t
            assert same_bits([run.data[c + "_hat"][i] for c in ("x", "y", "z", "psi")], eta_hat)
            assert same_bits([run.data[c + "_hat"][i] for c in ("u", "v", "w", "r")], nu_hat)
    # Not trivially equal: the vehicle moved and the thrusters worked.
    assert np.ptp(run.data["x"]) > 0.1 and np.max(np.abs(run.data["u1"])) > 0.01


def test_plant_steps_of_one_period_are_its_steps_one_by_one():
    scenario = load(HEAVY)
    whole, single = rovsmc.Plant(scenario), rovsmc.Plant(scenario)
    command = np.linspace(-5.0, 5.0, whole.thrusters)
    whole.step(0.01, command)
    for _ in range(round(0.01 / scenario.step)):
        single.step(scenario.step, command)
    assert whole.steps == single.steps == 50 and whole.time == single.time == 0.01
    assert same_bits(whole.eta, single.eta) and same_bits(whole.thrust, single.thrust)


# --- physics of the plant alone -----------------------------------------------------------------

@pytest.mark.parametrize("path,surge_force", [(None, 1.0), (HEAVY, 20.0), (VECTORED6, 20.0)])
def test_constant_thrust_gives_the_steady_speed_of_the_damping_balance(path, surge_force):
    # No disturbance; tau = (X, 0, W_B - W, 0) holds depth (g's heave term cancelled) and pushes
    # forward. In steady state X = -(X_u + X_u|u| |u|) u, with v = w = r = 0 (C(nu) nu = 0).
    scenario = load(path, ["disturbance.amplitude=[0, 0, 0, 0]"])
    vehicle = scenario.vehicle
    tau = np.array([surge_force, 0.0, vehicle["net_buoyancy"], 0.0])
    command = np.linalg.pinv(scenario.B) @ tau
    assert np.allclose(scenario.B @ command, tau, rtol=0, atol=1e-12)
    # Within the limits: the clamp leaves the command as it is.
    lower = np.array([t["max_backward"] for t in scenario.thrusters])
    upper = np.array([t["max_forward"] for t in scenario.thrusters])
    assert np.all(command > lower) and np.all(command < upper)
    plant = rovsmc.Plant(scenario)
    plant.step(30.0, command)
    a = -vehicle["vehicle"]["quadratic_damping"]["X_uu"]  # -X_u|u| [kg/m]
    b = -vehicle["vehicle"]["linear_damping"]["X_u"]  # -X_u [kg/s]
    steady = (-b + math.sqrt(b * b + 4.0 * a * surge_force)) / (2.0 * a)
    assert plant.nu[0] == pytest.approx(steady, rel=1e-9)
    assert np.max(np.abs(plant.nu[1:])) < 1e-9
    assert same_bits(plant.command, command)
    assert np.allclose(plant.thrust, command, rtol=0, atol=1e-12)


def test_unpowered_plant_drifts_with_the_current_of_the_overrides():
    # Neutrally buoyant (W_B = W = 50 N), no disturbance, no thrust: in a current the vehicle
    # ends up moving with the water, its earth-fixed velocity J(psi) nu = V_c (docs/model.md);
    # without one it stays at rest. The current's keys are the scenario's (with_overrides).
    still = load(None, ["disturbance.amplitude=[0, 0, 0, 0]", "vehicle.buoyancy=50"])
    drifting = still.with_overrides(["current.speed=0.2", "current.direction=1.0",
                                     "current.vertical=-0.05"])
    zero = np.zeros(len(still.thrusters))
    plant = rovsmc.Plant(drifting)
    plant.step(30.0, zero)
    psi = plant.eta[3]
    c, s = math.cos(psi), math.sin(psi)
    u, v, w, r = plant.nu
    earth = (c * u - s * v, s * u + c * v, w)
    expected = (0.2 * math.cos(1.0), 0.2 * math.sin(1.0), -0.05)
    assert np.allclose(earth, expected, rtol=0, atol=1e-6), (earth, expected)
    assert abs(r) < 1e-6
    at_rest = rovsmc.Plant(still)
    at_rest.step(30.0, zero)
    assert np.max(np.abs(at_rest.nu)) == 0.0
    # The run logs the current (earth-fixed) only when there is one.
    short = ["simulation.duration=1", "simulation.settling_time=0.5"]
    run = rovsmc.simulate(drifting.with_overrides(short), "antsmc")
    assert run.data["current_x"][-1] == pytest.approx(expected[0], abs=1e-15)
    assert run.data["current_z"][0] == -0.05
    assert "current_x" not in rovsmc.simulate(still.with_overrides(short), "antsmc").columns


def test_thrust_follows_the_command_with_the_first_order_lag():
    scenario = load(None)  # T_thr = 0.2 s on every thruster
    time_constant = scenario.thrusters[0]["time_constant"]
    plant = rovsmc.Plant(scenario)
    command = np.array([1.0, -0.5, 0.0, 0.25, -2.0])
    for _ in range(20):
        plant.step(0.05, command)
        expected = command * (1.0 - math.exp(-plant.time / time_constant))
        assert np.allclose(plant.thrust, expected, rtol=0, atol=1e-12), plant.time
    # Beyond a limit the force goes to the limit: max_forward 1.6 N, max_backward -3.2 N.
    plant.reset()
    assert plant.time == 0.0 and plant.steps == 0 and not np.any(plant.thrust)
    assert same_bits(plant.eta, scenario.initial["eta"]) and same_bits(plant.nu, scenario.initial["nu"])
    plant.step(0.2, [10.0, -10.0, 0.0, 0.0, 0.0])
    assert list(plant.command) == [1.6, -3.2, 0.0, 0.0, 0.0]
    assert np.allclose(plant.thrust[:2], np.array([1.6, -3.2]) * (1 - math.exp(-1)), atol=1e-12)


# --- bad input ----------------------------------------------------------------------------------

@pytest.mark.parametrize("dt,thrust,message", [
    (0.01, [0.0] * 4, "Plant.step: thrust has 4 entries; the scenario's vehicle has 5 thrusters"),
    (0.01, [0.0] * 6, "Plant.step: thrust has 6 entries"),
    (0.01, [0.0, float("nan"), 0, 0, 0], "Plant.step: thrust[1] = nan is not finite; allowed:"),
    (0.01, [0.0, 0, 0, float("inf"), 0], "Plant.step: thrust[3] = inf is not finite"),
    (float("nan"), [0.0] * 5, "Plant.step: dt = nan s is out of range; allowed: dt = n * "
                              "simulation.step = n * 0.0002 s"),
    (float("inf"), [0.0] * 5, "Plant.step: dt = inf s is out of range"),
    (0.0, [0.0] * 5, "Plant.step: dt = 0 s is out of range"),
    (-0.01, [0.0] * 5, "Plant.step: dt = -0.01 s is out of range"),
    (1e20, [0.0] * 5, "Plant.step: dt = 100000000000000000000 s is out of range"),
    (0.0001, [0.0] * 5, "Plant.step: dt = 0.0001 s is not an integer multiple of "
                        "simulation.step = 0.0002 s (0.5 steps)"),
    (0.0003, [0.0] * 5, "Plant.step: dt = 0.0003 s is not an integer multiple"),
])
def test_bad_input_is_refused_and_the_plant_does_not_move(dt, thrust, message):
    plant = rovsmc.Plant(load(None))
    plant.step(0.01, [1.0] * 5)
    eta, time = plant.eta, plant.time
    with pytest.raises(ValueError) as error:
        plant.step(dt, thrust)
    assert message in str(error.value)
    assert plant.time == time and same_bits(plant.eta, eta)


def test_bad_times_are_refused():
    scenario = load(None)
    for function in (scenario.reference, scenario.disturbance):
        with pytest.raises(ValueError, match="t = nan is not finite"):
            function(float("nan"))


# --- reference and disturbance ------------------------------------------------------------------

def test_reference_is_the_runs_eta_d():
    # The CSV's eta_d is evaluated in the RK4 stage by phase rotation from an anchor every 32
    # steps (StageTimeSignals): the anchor rows bit for bit, the others within a few ulp.
    scenario = load(None, ["simulation.settling_time=0", "simulation.duration=5"])
    run = rovsmc.simulate(scenario, "antsmc")
    columns = ["x_d", "y_d", "z_d", "psi_d"]
    every = round(scenario.log_interval / scenario.step)
    for i, t in enumerate(run.data["t"]):
        eta_d = scenario.reference(t)[0]
        logged = np.array([run.data[c][i] for c in columns])
        if (i * every) % 32 == 0:
            assert same_bits(logged, eta_d), t
        assert np.max(np.abs(logged - eta_d)) <= 1e-16, t
    # The derivatives are those of 0.1 sin(0.1 pi t) (Section IV).
    w = 0.1 * math.pi
    eta_d, rate, acceleration = scenario.reference(1.25)
    assert np.allclose(eta_d, 0.1 * math.sin(w * 1.25), rtol=1e-15, atol=0)
    assert np.allclose(rate, 0.1 * w * math.cos(w * 1.25), rtol=1e-14, atol=0)
    assert np.allclose(acceleration, -0.1 * w * w * math.sin(w * 1.25), rtol=1e-14, atol=0)


def test_disturbance_is_the_scenarios():
    scenario = load(None, ["disturbance.offset=[0.5, 0, 0, 0]"])
    d = scenario.disturbance(1.25)
    assert d.shape == (4,)
    assert d[0] == pytest.approx(0.5 + 0.1 * math.sin(0.2 * math.pi * 1.25), rel=1e-15)
    assert d[1] == pytest.approx(0.1 * math.sin(0.2 * math.pi * 1.25), rel=1e-15)


# --- accessors ----------------------------------------------------------------------------------

@pytest.mark.parametrize("path", VEHICLE_SCENARIOS)
def test_vehicle_thrusters_and_b_are_rovsmc_vehicle_json(path):
    scenario = load(path)
    args = ["vehicle", "--json"] + ([] if path is None else ["--scenario", path])
    report = json.loads(run_cli(*args).stdout)
    assert scenario.vehicle == report
    assert scenario.thrusters == report["thrusters"]
    b = scenario.B
    assert b.shape == (4, len(report["thrusters"]))
    assert same_bits(b, np.array(report["allocation_matrix"]))
    assert same_bits(scenario.allocation_matrix, b)
    assert same_bits(rovsmc.Controller(scenario, "antsmc").allocation_matrix, b)
    assert rovsmc.Plant(scenario).thrusters == b.shape[1]


def test_initial_values_are_the_scenarios():
    scenario = load(None, ["initial.eta=[0.1, 0.2, 0.3, 0.4]"])
    assert same_bits(scenario.initial["eta"], [0.1, 0.2, 0.3, 0.4])
    assert same_bits(scenario.initial["nu"], [0.0] * 4)
    assert same_bits(rovsmc.Plant(scenario).eta, [0.1, 0.2, 0.3, 0.4])


# --- pickling and text= -------------------------------------------------------------------------

@pytest.mark.parametrize("path", VEHICLE_SCENARIOS)
def test_pickle_round_trip_is_the_same_scenario(path):
    scenario = load(path, ["simulation.settling_time=0", "simulation.duration=1",
                           "controllers.smc.rate_hz=50"])
    back = pickle.loads(pickle.dumps(scenario))
    assert back.to_yaml() == scenario.to_yaml()
    assert back.path is None and back.overrides == []
    assert back.controllers == scenario.controllers
    for name in ("antsmc", "smc"):
        a, b = rovsmc.simulate(scenario, name), rovsmc.simulate(back, name)
        assert same_bits(a.array, b.array)
        assert a.metrics == b.metrics  # the scenario's name included
    assert copy.deepcopy(scenario).to_yaml() == scenario.to_yaml()
    # An unpickled scenario still takes overrides (on its text).
    assert back.with_overrides(["simulation.duration=2"]).duration == 2.0  # settling_time 0


def test_load_scenario_from_text():
    heavy_text = HEAVY.read_text()
    from_text = rovsmc.load_scenario(text=heavy_text, overrides=["simulation.log_interval=0.01"])
    from_file = rovsmc.load_scenario(str(HEAVY), ["simulation.log_interval=0.01"])
    assert from_text.to_yaml() == from_file.to_yaml()
    assert from_text.path is None and from_text.overrides == ["simulation.log_interval=0.01"]
    # A relative vehicle path starts at base_dir (the working directory by default).
    text = VECTORED6.read_text()
    assert "vehicle: bluerov2_vectored6.yaml" in text
    with pytest.raises(rovsmc.ScenarioError, match="bluerov2_vectored6.yaml"):
        rovsmc.load_scenario(text=text)
    vectored = rovsmc.load_scenario(text=text, base_dir=VECTORED6.parent)
    assert vectored.to_yaml() == rovsmc.load_scenario(str(VECTORED6)).to_yaml()
    assert vectored.with_overrides(["simulation.duration=20"]).duration == 20.0
    # Errors name the text's line and column.
    with pytest.raises(rovsmc.ScenarioError) as error:
        rovsmc.load_scenario(text="simulation:\n  step: -0.001\n")
    assert str(error.value).startswith("<text>:2:9: simulation.step: -0.001 is out of range")
    with pytest.raises(rovsmc.ScenarioError, match="the scenario text is empty"):
        rovsmc.load_scenario(text=" \n")
    with pytest.raises(ValueError, match="give path or text=, not both"):
        rovsmc.load_scenario(str(HEAVY), text=heavy_text)
    with pytest.raises(ValueError, match="base_dir= is for text="):
        rovsmc.load_scenario(str(HEAVY), base_dir=SOURCE_DIR)


# --- version and reprs --------------------------------------------------------------------------

def test_version_is_the_projects():
    assert re.fullmatch(r"\d+\.\d+\.\d+", rovsmc.__version__)
    assert run_cli("--version").stdout.strip() == f"rovsmc {rovsmc.__version__}"


def test_reprs_say_what_the_object_is():
    heavy = load(HEAVY)
    assert repr(heavy) == (f"<rovsmc.Scenario {HEAVY}: 8 thrusters, 3 controller(s) "
                           "(antsmc, ntsmc, smc), 50 s at step 0.0002 s>")
    plant = rovsmc.Plant(heavy)
    plant.step(0.5, [0.0] * 8)
    assert repr(plant) == f"<rovsmc.Plant {HEAVY}: 8 thrusters, t = 0.5 s, step 0.0002 s>"
    controller = rovsmc.Controller(heavy, "antsmc", rate_hz=50)
    assert repr(controller) == ("<rovsmc.Controller 50 Hz, 100 rk4 sub-steps, 8 thrusters, "
                                "0 updates>")
    run = rovsmc.simulate(load(None, ["simulation.settling_time=0", "simulation.duration=0.01"]),
                          "smc")
    assert repr(run) == "<rovsmc.Run smc: ok, 11 rows x 42 columns>"
    result = rovsmc.study(SOURCE_DIR / "studies" / "model_error.yaml", samples=2, threads=1)
    assert re.fullmatch(r"<rovsmc\.StudyResult \d+ runs, \d+ ok>", repr(result))
    assert repr(result).startswith(f"<rovsmc.StudyResult {len(result)} runs")


def test_ctrl_c_stops_a_long_step_at_a_whole_step():
    # A long step runs with the GIL released (another thread runs meanwhile) and stops at a
    # whole step on SIGINT, as Ctrl-C sends it.
    import os
    import subprocess
    import threading
    import time
    plant = rovsmc.Plant(load(None))
    ticks = []
    ticker = threading.Thread(target=lambda: [ticks.append(time.sleep(0.01)) for _ in range(20)])
    kill = subprocess.Popen(["/bin/sh", "-c", f"sleep 0.5; kill -INT {os.getpid()}"])
    start = time.monotonic()
    ticker.start()
    with pytest.raises(KeyboardInterrupt):
        plant.step(1e5, [0.0] * 5)  # 5e8 steps: a minute or more, unless interrupted
    elapsed, during = time.monotonic() - start, len(ticks)
    kill.wait()
    ticker.join()
    assert elapsed < 5.0
    assert during >= 10  # the other thread ran while the plant stepped (it needs 0.2 s of 0.5)
    assert 0 < plant.steps < 5e8
    assert plant.time == pytest.approx(plant.steps * 0.0002, rel=1e-12)
    plant.step(0.01, [0.0] * 5)  # and it goes on
