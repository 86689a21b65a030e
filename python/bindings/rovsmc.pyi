"""rovsmc: output-feedback adaptive terminal sliding-mode control of an underwater vehicle
(Wang, Gu, Gao, Zhu), from Python. The same scenarios, numbers and messages as the `rovsmc`
command line; runs come back as numpy arrays (docs/python.md)."""

from os import PathLike
from typing import Any, Callable, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

_Vector = Union[Sequence[float], npt.NDArray[np.float64]]
_Path = Union[str, PathLike[str]]
_Array = npt.NDArray[np.float64]

__version__: str
"""The project's version (CMake's project(VERSION)), as `rovsmc --version` gives it."""

class ScenarioError(ValueError):
    """A scenario that cannot be read, parsed or validated, or a bad override: the message is
    the command line's (file:line:col: key: value is out of range; allowed: ...)."""

class StudyError(ValueError):
    """A study that cannot be read, is invalid or fails: rovsmc.study raises no other error
    but OutputError and KeyboardInterrupt."""

class TuningError(ValueError):
    """A tuning file that cannot be read, is invalid or fails: rovsmc.tune raises no other
    error but OutputError and KeyboardInterrupt."""

class OutputError(OSError):
    """A file that cannot be written."""

class SimulationDiverged(RuntimeError):
    """A run stopped by a numerical fault."""

    time: float
    """When [s]."""
    state: str
    """The state component that failed, e.g. 'u_hat'."""
    value: float
    """Its value (non-finite or beyond simulation.divergence_limit)."""
    run: Run
    """The partial run, status 'diverged', rows up to the fault."""

class Scenario:
    """A validated scenario: time grid, vehicle, thrusters, reference, disturbance, sensor and
    the controllers to compare. Picklable (through its YAML, bit for bit)."""

    @property
    def path(self) -> Optional[str]: ...
    @property
    def overrides(self) -> list[str]: ...
    @property
    def controllers(self) -> list[str]:
        """The controllers' names, in file order."""
    @property
    def duration(self) -> float: ...
    @property
    def step(self) -> float: ...
    @property
    def log_interval(self) -> float: ...
    def to_yaml(self) -> str:
        """The scenario as YAML with every key explicit (what `rovsmc scenario` prints)."""
    def with_overrides(self, overrides: Sequence[str]) -> Scenario:
        """A new Scenario with `overrides` ('KEY.PATH=VALUE', as --set) applied after this
        one's. Raises ScenarioError."""
    @property
    def vehicle(self) -> dict[str, Any]:
        """The resolved vehicle as `rovsmc vehicle --json` prints it: frame, vehicle,
        vehicle_units, inertia, net_buoyancy, saturate, thrusters, allocation_matrix,
        allocation_pseudoinverse, rank, dof_range."""
    @property
    def thrusters(self) -> list[dict[str, Any]]:
        """One dict per thruster (u1, u2, ...): name, position [m], direction, max_forward,
        max_backward [N], time_constant [s]."""
    @property
    def allocation_matrix(self) -> _Array:
        """B of eq. (7), 4 x thrusters: the body force of thruster forces f is B @ f."""
    @property
    def B(self) -> _Array:
        """allocation_matrix."""
    @property
    def initial(self) -> dict[str, _Array]:
        """The initial eta, nu (the plant's), eta_hat, nu_hat (the observer's)."""
    def reference(self, t: float) -> tuple[_Array, _Array, _Array]:
        """(eta_d, eta_d_dot, eta_d_ddot) at t [s]: the simulation's reference signal."""
    def disturbance(self, t: float) -> _Array:
        """d(t), earth-fixed [N, N, N, N m]."""

def load_scenario(path: Optional[_Path] = None, overrides: Sequence[str] = (), *,
                  text: Optional[str] = None, base_dir: Optional[_Path] = None,
                  allow_plugins: Sequence[_Path] = ()) -> Scenario:
    """Reads the scenario file `path` (None: the built-in paper scenario), or parses the YAML
    `text` (relative vehicle paths from `base_dir`, default the working directory), and
    applies `overrides` in order. A plugin law's library loads only when listed in
    `allow_plugins` (as --allow-plugin). Raises ScenarioError with the command line's
    message."""

class Run:
    """The log and metrics of one simulated controller."""

    controller: str
    status: str
    """'ok', or 'diverged'."""
    data: dict[str, npt.NDArray[np.float64]]
    """CSV column name ('t', 'x', ..., 'u1', ...) -> one value per log row, keyed and ordered
    like `rovsmc run`'s CSV header."""
    metrics: dict[str, Any]
    """The controller's entry in metrics.json."""
    columns: list[str]
    final_time: float
    @property
    def array(self) -> npt.NDArray[np.float64]:
        """The data as one (columns, rows) array; data's arrays are its rows."""
    def to_csv(self, path: _Path) -> None:
        """Writes the run as `rovsmc run` writes NAME.csv, byte for byte."""
    def __len__(self) -> int: ...

def simulate(scenario: Scenario, controller: Any, log_interval: Optional[float] = None,
             check: bool = True, *, rate_hz: Optional[float] = None,
             name: Optional[str] = None) -> Run:
    """Simulates `controller` on `scenario` as `rovsmc run` does: a name of the scenario's, or
    your own law (a callable f(t, eta, eta_d, eta_d_dot, eta_d_ddot) -> tau or an object with
    that update()); for a scenario's law.type external controller (`name`, None: its only one)
    the law or a factory(parameters) -> law (docs/python.md). A numerical fault raises
    SimulationDiverged (check=False: returns the Run with status 'diverged'). Releases the GIL;
    Ctrl-C raises KeyboardInterrupt within a fraction of a second."""

class StudyResult:
    """The runs and summary of a robustness study."""

    runs: dict[str, npt.NDArray[Any]]
    """runs.csv's columns: sample, the drawn values, controller, status, reason, the metrics
    (NaN unless status is 'ok', and past a vehicle's last thruster in a study of several)."""
    summary: dict[str, Any]
    """summary.json."""
    thrusters: dict[str, Any]
    """thrusters.json: thruster_columns, the base's thruster names, and {key, value, thrusters}
    for every sweep value or choice of a key that gives another vehicle."""
    def to_csv(self, path: _Path) -> None:
        """Writes runs.csv as `rovsmc study` does, byte for byte."""
    def write(self, directory: _Path) -> None:
        """Writes runs.csv, summary.json, summary.md and thrusters.json in `directory`."""
    def __len__(self) -> int: ...

def study(path: _Path, samples: Optional[int] = None,
          threads: Optional[int] = None, *, allow_plugins: Sequence[_Path] = (),
          controller: Optional[Callable[[dict[str, Any]], Any]] = None) -> StudyResult:
    """Runs a study file as `rovsmc study` does (threads None: every core; same results for
    any thread count); `controller`: the factory(parameters) -> law of its law.type external
    controllers, called once per run. Raises StudyError (bad file, samples or threads, an
    exception of the controller naming it, or any other failure of the study); Ctrl-C raises
    KeyboardInterrupt."""

def tune(path: _Path, directory: Optional[_Path] = None, *,
         max_evaluations: Optional[int] = None, threads: Optional[int] = None,
         allow_plugins: Sequence[_Path] = (),
         controller: Optional[Callable[[dict[str, Any]], Any]] = None) -> dict[str, Any]:
    """Tunes with a tuning file as `rovsmc tune` does, writing its outputs in `directory` when
    given; `controller` as for study(). Returns {values, start, objective, start_objective,
    feasible, best, evaluations, stop_reason, summary}. Raises TuningError, OutputError;
    Ctrl-C raises KeyboardInterrupt."""

class ControllerFault(RuntimeError):
    """Raised by Controller.update (raise_on_fault=True) when the kernel replaced an input, its
    state or its output (docs/kernel.md, "Bad inputs"), after the update: the kernel has moved
    on and `result` holds the safe command it computed."""

    flags: tuple[str, ...]
    """What was replaced, as last["status"]: 'time_invalid', 'measurement_rejected',
    'reference_held', 'state_reset', 'command_replaced'."""
    time: float
    """The update's time [s] (the previous t + period when t was not finite)."""
    result: dict[str, Any]
    """The update's result, as Controller.last."""

class Controller:
    """The sampled-data kernel of a scenario's controller: once per period, update() with the
    measured position returns the thruster command to hold until the next update."""

    raise_on_fault: bool
    """True: update() raises ControllerFault when it replaced something."""

    def __init__(self, scenario: Scenario, controller: str,
                 rate_hz: Optional[float] = None, raise_on_fault: bool = False) -> None: ...
    def reset(self, eta_hat: Optional[_Vector] = None,
              nu_hat: Optional[_Vector] = None) -> None:
        """Back to the start (None: the scenario's initial estimates)."""
    def update(self, t: float, y: _Vector, eta_d: _Vector, eta_d_dot: _Vector,
               eta_d_ddot: _Vector) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64],
                                             npt.NDArray[np.float64]]:
        """One control period: returns (command per thruster [N], eta_hat, nu_hat). Any
        values: a NaN, inf or magnitude beyond 1e9 is replaced, the command stays finite (and
        within the thruster limits) and last["status"] says what was replaced."""
    @property
    def last(self) -> dict[str, Any]:
        """The latest update's time, command, tau, eta_hat, nu_hat, sliding_variable,
        switching_gain, gamma2 and status (a tuple of flag names, () when every input was used
        as given; see ControllerFault.flags)."""
    @property
    def period(self) -> float: ...
    @property
    def substeps(self) -> int: ...
    @property
    def integrator(self) -> str: ...
    @property
    def thrusters(self) -> int: ...
    @property
    def allocation_matrix(self) -> npt.NDArray[np.float64]:
        """B of eq. (7), 4 x thrusters: the body force of thruster forces f is B @ f."""
    @property
    def updates(self) -> int: ...

class Plant:
    """The scenario's true plant (vehicle, thrusters with lag and limits, disturbance), stepped
    with held thruster commands; simulate()'s plant, bit for bit."""

    def __init__(self, scenario: Scenario) -> None: ...
    def reset(self) -> None:
        """Back to t = 0 at the scenario's initial eta and nu, thrust zero."""
    def step(self, dt: float, thrust: _Vector) -> None:
        """Advances by dt [s] (a whole number of simulation.step) with `thrust` [N] per
        thruster held (clamped to the limits). Raises ValueError for bad input. A long step
        (32768 RK4 steps or more) releases the GIL; Ctrl-C raises KeyboardInterrupt."""
    @property
    def eta(self) -> _Array:
        """(x, y, z, psi) [m, rad], earth-fixed."""
    @property
    def nu(self) -> _Array:
        """(u, v, w, r) [m/s, rad/s], body-fixed."""
    @property
    def thrust(self) -> _Array:
        """The actual (lagged) thruster forces [N]."""
    @property
    def command(self) -> _Array:
        """The command the last step held, after clamping [N]."""
    @property
    def time(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def step_size(self) -> float: ...
    @property
    def thrusters(self) -> int: ...
