"""A Python controller in a scenario's law slot (law.type external, docs/python.md "Your own
controller"): run by rovsmc.simulate, a study over its parameters with rovsmc.study, a tuning of
them with rovsmc.tune; the errors of the controller and of its factory; the command line's
refusal."""

import math
import os
import signal
import subprocess
import sys
import time

import pytest

import rovsmc
from conftest import run_cli, same_bits

SCENARIO = """\
simulation: {duration: 10, settling_time: 5}
controllers:
  pd:
    law: {type: external}
    parameters: {kp: 20, kd: 10}
    rate_hz: 100
"""


class PD:
    """A PD law on a finite difference of the measured position, rotated into the body frame;
    its gains kp, kd from the slot's parameters (psi: a quarter and a fifth of them)."""

    made = []  # the parameters of every instance made, in order

    def __init__(self, parameters):
        PD.made.append(dict(parameters))
        kp, kd = parameters["kp"], parameters["kd"]
        self.kp = [kp, kp, kp, kp / 4]
        self.kd = [kd, kd, kd, kd / 5]
        self.period = 0.01

    def reset(self):
        self.last = None

    def update(self, t, eta, eta_d, eta_d_dot, eta_d_ddot):
        rate = [0.0] * 4 if self.last is None else [(a - b) / self.period
                                                    for a, b in zip(eta, self.last)]
        self.last = list(eta)
        f = [self.kp[i] * (eta_d[i] - eta[i]) + self.kd[i] * (eta_d_dot[i] - rate[i])
             for i in range(4)]
        c, s = math.cos(eta[3]), math.sin(eta[3])
        return [c * f[0] + s * f[1], -s * f[0] + c * f[1], f[2], f[3]]


@pytest.fixture
def files(tmp_path):
    (tmp_path / "pd.yaml").write_text(SCENARIO)
    (tmp_path / "study.yaml").write_text(
        "base: pd.yaml\ncontrollers: [pd]\nsamples: 2\nseed: 3\n"
        "sweep:\n  controllers.pd.parameters.kp: {values: [2, 20, 80]}\n"
        "vary:\n  disturbance.amplitude: {uniform: [0, 0.2]}\n")
    (tmp_path / "tune.yaml").write_text(
        "base: pd.yaml\ncontroller: pd\n"
        "tune:\n  controllers.pd.parameters.kp: {min: 1, max: 100, scale: log, start: 2}\n"
        "samples:\n  count: 2\n  seed: 1\n"
        "  vary:\n    disturbance.amplitude: {uniform: [0, 0.2]}\n"
        "objective: {metric: tracking_rms.max, aggregate: mean}\n"
        "optimizer: {algorithm: bobyqa, max_evaluations: 8}\n")
    return tmp_path


def test_simulate_runs_the_slot_with_a_factory_or_a_law(files):
    scenario = rovsmc.load_scenario(files / "pd.yaml")
    PD.made.clear()
    run = rovsmc.simulate(scenario, PD)  # a class: the factory, given the slot's parameters
    assert PD.made == [{"kp": 20.0, "kd": 10.0}]
    assert run.controller == "pd" and run.status == "ok"
    assert run.metrics["sampling"]["rate_hz"] == 100
    assert all(run.metrics["tracking_rms"][d] < 0.05 for d in ("x", "y", "z"))
    # The law itself, and a factory function: the same run, bit for bit.
    law = rovsmc.simulate(scenario, PD({"kp": 20.0, "kd": 10.0}))
    made = rovsmc.simulate(scenario, lambda parameters: PD(parameters))
    for other in (law, made):
        assert other.metrics == run.metrics
        assert same_bits(other.array, run.array)
    # The slot has no law of its own: by name it is refused, and so by the kernel.
    with pytest.raises(ValueError, match="law.type external, a law the host supplies"):
        rovsmc.simulate(scenario, "pd")
    with pytest.raises(ValueError, match="law.type external: the controller kernel"):
        rovsmc.Controller(scenario, "pd")


def test_a_study_over_the_python_controllers_gain(files):
    PD.made.clear()
    one = rovsmc.study(str(files / "study.yaml"), controller=PD, threads=1)
    assert sorted(p["kp"] for p in PD.made) == [2, 2, 20, 20, 80, 80]
    assert all(p["kd"] == 10 for p in PD.made)
    two = rovsmc.study(str(files / "study.yaml"), controller=PD, threads=2)
    assert list(one.runs) == list(two.runs)
    for name, column in one.runs.items():
        if column.dtype.kind == "f":
            assert same_bits(column, two.runs[name]), name
        else:
            assert list(column) == list(two.runs[name]), name
    assert list(one.runs["status"]) == ["ok"] * 6
    kp = one.runs["controllers.pd.parameters.kp"]
    rms = one.runs["tracking_rms_x"]
    # A stiffer PD tracks better: every sample at kp 80 beats every one at kp 2.
    assert rms[kp == 80].max() < rms[kp == 2].min()
    assert one.summary["runs_done"] == one.summary["runs_total"] == 6
    one.write(files / "out")
    assert (files / "out" / "runs.csv").read_text().count(",pd,ok,") == 6


def test_a_tuning_of_the_python_controllers_gain_improves_it(files):
    result = rovsmc.tune(str(files / "tune.yaml"), files / "tuned", controller=PD, threads=2)
    assert result["start"] == {"controllers.pd.parameters.kp": 2.0}
    assert result["objective"] < 0.5 * result["start_objective"]
    assert result["values"]["controllers.pd.parameters.kp"] > 2.0
    assert 1 < result["evaluations"] <= 8
    tuned = (files / "tuned" / "tuned.yaml").read_text()
    assert "type: external" in tuned and "kp: " in tuned
    assert (files / "tuned" / "history.csv").read_text().count("\n") == result["evaluations"] + 1
    # tuned.yaml is a scenario whose slot takes the controller again, at the tuned gain.
    PD.made.clear()
    rovsmc.simulate(rovsmc.load_scenario(files / "tuned" / "tuned.yaml"), PD)
    assert PD.made[0]["kp"] == result["values"]["controllers.pd.parameters.kp"]
    # Any thread count, the same tuning.
    again = rovsmc.tune(str(files / "tune.yaml"), controller=PD, threads=1)
    assert again["values"] == result["values"] and again["objective"] == result["objective"]


def test_errors_name_the_controller_and_the_python_exception(files):
    study = str(files / "study.yaml")

    def bad_factory(parameters):
        return 1 / 0

    with pytest.raises(rovsmc.StudyError,
                       match=r"rovsmc.study: the Python controller 'pd' could not be made: "
                             r"the factory raised: ZeroDivisionError: division by zero") as e:
        rovsmc.study(study, controller=bad_factory, threads=2)
    assert isinstance(e.value.__cause__, ZeroDivisionError)

    class Boom(PD):
        def update(self, t, *rest):
            if t >= 0.5:
                raise RuntimeError("boom")
            return [0.0] * 4

    for threads in (1, 2):
        with pytest.raises(rovsmc.StudyError,
                           match=r"the Python controller 'pd' raised at t = 0.5 s: "
                                 r"RuntimeError: boom") as e:
            rovsmc.study(study, controller=Boom, threads=threads)
        assert isinstance(e.value.__cause__, RuntimeError)
    with pytest.raises(rovsmc.TuningError, match=r"rovsmc.tune: the Python controller 'pd' "
                                                 r"raised at t = 0.5 s: RuntimeError: boom"):
        rovsmc.tune(str(files / "tune.yaml"), files / "boom", controller=Boom)
    assert not (files / "boom" / "tuned.yaml").exists()
    assert not (files / "boom" / "tuned.partial.yaml").exists()

    class Interrupted(PD):
        def update(self, t, *rest):
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        rovsmc.study(study, controller=Interrupted, threads=2)
    with pytest.raises(rovsmc.StudyError, match="returned 42, neither a callable"):
        rovsmc.study(study, controller=lambda parameters: 42)
    with pytest.raises(rovsmc.StudyError, match="controller= is a factory"):
        rovsmc.study(study, controller=3)
    # Without controller=, the slot has no law: the study file is refused as on the command
    # line.
    with pytest.raises(rovsmc.StudyError, match="law.type: external is a law the host"):
        rovsmc.study(study)
    # The module works on after all of these.
    assert len(rovsmc.study(study, controller=PD, samples=1)) == 3


def test_the_command_line_refuses_the_slot(files):
    r = run_cli("run", "--scenario", files / "pd.yaml", "-q", "--out", files / "cli", check=False)
    assert r.returncode == 2
    assert "controllers.pd.law.type: external is a law the host program supplies" in r.stderr
    assert "run it from Python" in r.stderr


CHILD = r"""
import sys, time, rovsmc
sys.path.insert(0, sys.argv[2])
from test_external import PD
print("ready", flush=True)
try:
    rovsmc.study(sys.argv[1], samples=100000, threads=2, controller=PD)
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", time.monotonic(), flush=True)
print("after", len(rovsmc.study(sys.argv[1], samples=1, controller=PD)), flush=True)
"""


def test_sigint_stops_a_study_of_a_python_controller(files):
    child = subprocess.Popen([sys.executable, "-c", CHILD, str(files / "study.yaml"),
                              os.path.dirname(__file__)],
                             stdout=subprocess.PIPE, text=True, env=os.environ)
    assert child.stdout.readline().strip() == "ready"
    time.sleep(1.5)
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=60)
    lines = out.splitlines()
    assert lines[0].startswith("interrupted"), out
    assert float(lines[0].split()[1]) - sent < 1.0
    assert lines[1] == "after 3"
    assert child.returncode == 0
