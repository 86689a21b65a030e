"""Reading what `rovsmc paper` and `rovsmc study` write, and writing files atomically.

The one loader of the Python helpers: rovsmc_plot.py (figures and report of `rovsmc paper`)
and rovsmc_study_plot.py (figures of `rovsmc study`). CSV columns are read by their header
names and metrics by their keys in the JSON, never by position. Errors are InputError (bad
input, exit 2) or OutputError (cannot write, exit 1), one line naming the file (and line).

Only the standard library and numpy (passed in, so that a missing numpy is reported by the
caller) are used.
"""

import csv
import json
import math
import os
import re
import tempfile
import warnings

EXIT_OK, EXIT_OUTPUT, EXIT_INPUT = 0, 1, 2

CONTROLLERS = ["antsmc", "ntsmc", "smc"]
BL_RUNS = [c + "_bl" for c in CONTROLLERS]
RUNS = CONTROLLERS + BL_RUNS
NAME = {"antsmc": "ANTSMC", "ntsmc": "NTSMC", "smc": "SMC"}   # the paper's names

DOF = ["x", "y", "z", "psi"]      # position eta, earth-fixed [m, m, m, rad]
NU = ["u", "v", "w", "r"]         # velocity nu, body-fixed [m/s, m/s, m/s, rad/s]
# The thruster forces are the columns u1..uN, N the vehicle's thruster count (a run-time value:
# found in the CSV header, never assumed).
THRUSTER_COLUMN = re.compile(r"u([1-9][0-9]*)")

# The columns of a run's CSV (top-level README) that the figures and the report read, by name,
# besides u1..uN. A file may have more (the sensor's readings x_meas..., tau_*, s_*, the
# commands f1_cmd...) and in any order.
COLUMNS = (["t"] + DOF + NU + [d + "_hat" for d in DOF] + [v + "_hat" for v in NU]
           + [d + "_d" for d in DOF] + ["K_" + d for d in DOF]
           + ["gamma2_" + d for d in DOF])

# The paper's vehicle, POLARIS (Table I, eq. 7): five thrusters, u1-u4 horizontal, u5 vertical.
# Figs. 11-14 and 16-19 are about these five; another vehicle gets one figure of its N thrusters
# per run instead (rovsmc_figures.py), and its report applies the paper's criteria without
# claiming the paper's figures (rovsmc_report.py).
PAPER_THRUSTERS = 5
PAPER_VEHICLE = "polaris"   # the name of vehicles/polaris.yaml
# The paper's figures of POLARIS's thrusters and the runs they show: Figs. 11-13 u1-u4 of one
# run each, Fig. 14 u5 of all three, Figs. 16-19 the same with boundary layer. For another
# vehicle each run has one figure of its N thrusters instead, thruster_figure(run).
PAPER_THRUSTER_FIGURES = {11: ["antsmc"], 12: ["ntsmc"], 13: ["smc"], 14: CONTROLLERS,
                          16: ["antsmc_bl"], 17: ["ntsmc_bl"], 18: ["smc_bl"], 19: BL_RUNS}


# The figures of `rovsmc compare` (DIR/figures/NAME.png, .svg) of all its runs together; each run
# has thruster_figure(run) besides.
COMPARE_FIGURES = ["tracking", "estimate_errors"]


def thruster_figure(run):
    """The base name of the file (in DIR/figures) of run's thruster forces, for a vehicle other
    than POLARIS."""
    return "thrusters_" + run


class InputError(Exception):
    pass


class ColumnMismatch(InputError):
    """A runs.csv whose rows and header disagree, or without a column a reader needs."""


class OutputError(Exception):
    pass


def fmt(v):
    """The one number format of report.md and the figures' labels: 4 significant digits,
    null as an em dash."""
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)) or hasattr(v, "__float__"):
        v = float(v)
        if math.isinf(v):
            return "∞" if v > 0 else "−∞"
        return f"{v:.4g}"
    return str(v)


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _read_text(path, hint):
    try:
        with open(path, "r", encoding="utf-8") as f:
            return f.read()
    except FileNotFoundError:
        raise InputError(f"{path}: no such file ({hint})")
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}")
    except UnicodeDecodeError:
        raise InputError(f"{path}: not UTF-8 text")


def read_json(path, hint):
    """The top-level object of a JSON file."""
    text = _read_text(path, hint)
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise InputError(f"{path}:{e.lineno}:{e.colno}: malformed JSON: {e.msg}")
    if not isinstance(data, dict):
        raise InputError(f"{path}: malformed: the top level is not an object")
    return data


# ---------------------------------------------------------------------------------------------
# rovsmc paper: metrics.json and data/<run>.csv

PAPER_HINT = "run `rovsmc paper --out DIR` first"


def axis_metric(value):
    """True for a per-DOF or per-thruster metric: an object of numbers (or nulls)."""
    return (isinstance(value, dict) and bool(value)
            and all(v is None or is_number(v) for v in value.values()))


class Metrics:
    """DIR/metrics.json of `rovsmc paper`; every run in RUNS must have status ok."""

    def __init__(self, path, runs=RUNS):
        self.path = path
        self.data = read_json(path, PAPER_HINT)
        self.duration = self.number("settings", "duration")
        self.step = self.number("settings", "step")
        self.log_interval = self.number("settings", "log_interval")
        self.settling = self.number("settings", "settling_time")
        self.band = self.number("settings", "convergence_band")
        self.observer_band = self.number("settings", "observer_convergence_band")
        if not (self.duration > 0 and self.log_interval > 0 and 0 <= self.settling < self.duration):
            raise InputError(f"{path}: settings: inconsistent duration/log_interval/settling_time")
        self.settings = self.get("settings")
        self.schema = self.read_schema()
        for run in runs:
            self.run_checks(run)

    SHAPES = ("per_dof", "per_thruster", "scalar")

    def read_schema(self):
        """metrics.json's "metric_schema" (the metric list declared once in the library:
        name, unit, shape, components) as {name: entry}; None for the output of a rovsmc
        that did not write it."""
        if "metric_schema" not in self.data:
            return None
        entries = self.data["metric_schema"]
        if not isinstance(entries, list):
            raise InputError(f"{self.path}: malformed: metric_schema is not a list")
        schema = {}
        for i, e in enumerate(entries):
            where = f"{self.path}: malformed: metric_schema[{i}]"
            if not isinstance(e, dict):
                raise InputError(f"{where} is not an object")
            for key, kind in (("name", str), ("unit", str), ("shape", str),
                              ("components", list)):
                if not isinstance(e.get(key), kind):
                    raise InputError(f"{where}.{key} is {json.dumps(e.get(key))}, expected a "
                                     + ("list" if kind is list else "string"))
            if e["shape"] not in self.SHAPES:
                raise InputError(f"{where}.shape is {json.dumps(e['shape'])}; allowed: "
                                 + ", ".join(self.SHAPES))
            schema[e["name"]] = e
        return schema

    def unit(self, name):
        """The unit of metric `name` from metric_schema ("" if none), None without a schema."""
        return None if self.schema is None or name not in self.schema \
            else self.schema[name]["unit"]

    def get(self, *keys):
        v = self.data
        for i, k in enumerate(keys):
            if not isinstance(v, dict) or k not in v:
                raise InputError(f"{self.path}: malformed: missing key {'.'.join(keys[:i + 1])}")
            v = v[k]
        return v

    def number(self, *keys, nullable=False):
        v = self.get(*keys)
        if v is None and nullable:
            return None
        if not is_number(v):
            raise InputError(f"{self.path}: malformed: {'.'.join(keys)} is "
                             f"{json.dumps(v)}, expected a finite number"
                             + (" or null" if nullable else ""))
        return float(v)

    def run_checks(self, run):
        """A run must be complete; every metric it has is a number or null, or an object of
        numbers or nulls (per DOF or per thruster), whatever its name."""
        c = self.get("controllers", run)
        if not isinstance(c, dict):
            raise InputError(f"{self.path}: malformed: controllers.{run} is not an object")
        status = self.get("controllers", run, "status")
        if status != "ok":
            raise InputError(f"{self.path}: controllers.{run}.status is {json.dumps(status)}: "
                             f"the run did not complete, nothing to plot")
        self.number("controllers", run, "simulated_time")
        for name, e in (self.schema or {}).items():
            if name not in c:
                raise InputError(f"{self.path}: malformed: missing key controllers.{run}.{name} "
                                 "(declared in metric_schema)")
            if e["shape"] == "scalar":
                self.number("controllers", run, name, nullable=True)
                continue
            components = e["components"]
            if isinstance(c[name], list) and len(c[name]) == len(components):
                # A list of values in the order of the components (the per-thruster metrics
                # u1..uN): read by component name like an object.
                c[name] = dict(zip(components, c[name]))
            if not isinstance(c[name], dict) or list(c[name]) != components:
                raise InputError(f"{self.path}: malformed: controllers.{run}.{name} must be an "
                                 f"object with the keys {', '.join(components)} or a list of "
                                 f"{len(components)} values (metric_schema)")
        for key, value in c.items():
            if key in ("status", "sampling", "fault"):
                continue   # how the run went and how its controller ran, not numbers
            if isinstance(value, list):
                raise InputError(f"{self.path}: malformed: controllers.{run}.{key} is a list "
                                 "but metric_schema does not declare its components")
            if isinstance(value, dict):
                for sub in value:
                    self.number("controllers", run, key, sub, nullable=True)
            else:
                self.number("controllers", run, key, nullable=True)

    def c(self, run, key, sub=None):
        """Metric `key` of `run` by name (and `sub`, a DOF or thruster name); a missing one is
        malformed input."""
        return self.get("controllers", run, key) if sub is None else \
            self.number("controllers", run, key, sub, nullable=True)

    def metric_names(self, run):
        """(per-axis metric names, scalar metric names) of a run, in metrics.json's order."""
        c = self.data["controllers"][run]
        axes = [k for k, v in c.items() if k not in ("sampling", "fault") and axis_metric(v)]
        scalars = [k for k, v in c.items() if not isinstance(v, dict)]
        return axes, scalars

    def boundary_layer(self):
        for keys in (("boundary_layer",), ("settings", "boundary_layer")):
            v = self.data
            for k in keys:
                v = v.get(k) if isinstance(v, dict) else None
            if is_number(v):
                return float(v)
        return None


def _loadtxt_message(path, msg, header):
    """numpy.loadtxt's error as 'FILE:LINE: ...' (its conversion errors count data rows from
    0 and columns from 1; its column-count errors count rows from 1)."""
    m = re.search(r"could not convert string (.*) to float64 at row (\d+), column (\d+)", msg)
    if m:
        line, col = int(m.group(2)) + 2, int(m.group(3))
        name = header[col - 1] if 1 <= col <= len(header) else f"#{col}"
        return f"{path}:{line}: malformed: column '{name}' is {m.group(1)}, not a number"
    m = re.search(r"the number of columns changed from (\d+) to (\d+) at row (\d+)", msg)
    if m:
        before, after, row = int(m.group(1)), int(m.group(2)), int(m.group(3))
        if before != len(header):   # the first data row was the odd one
            return f"{path}:2: malformed: {before} columns, expected {len(header)}"
        return f"{path}:{row + 1}: malformed: {after} columns, expected {len(header)}"
    return f"{path}: malformed data: {msg.split('; use `usecols`')[0].strip()}"


def _header(f, path):
    try:
        header = f.readline().rstrip("\r\n").split(",")
    except UnicodeDecodeError:
        raise InputError(f"{path}: not UTF-8 text")
    seen = set()
    for i, name in enumerate(header):
        if name in seen:
            raise InputError(f"{path}:1: malformed header: column {i + 1} '{name}' repeats an "
                             "earlier column")
        seen.add(name)
    missing = [c for c in COLUMNS if c not in seen]
    if missing:
        more = f" (and {len(missing) - 1} more)" if len(missing) > 1 else ""
        raise InputError(f"{path}:1: malformed header: no column '{missing[0]}'{more}; the "
                         "rovsmc CSV (top-level README) has t, x..psi, u..r, x_hat.., u_hat.., "
                         "x_d.., u1..uN, K_*, gamma2_*")
    return header, thruster_columns(header, path)


def thruster_columns(header, path):
    """The thruster force columns of a CSV header, u1..uN in order: N is the number of columns
    named u<k> (k = 1, 2, ...), which must be u1..uN without a gap."""
    numbers = sorted(int(m.group(1)) for m in map(THRUSTER_COLUMN.fullmatch, header) if m)
    if not numbers:
        raise InputError(f"{path}:1: malformed header: no thruster column u1; the rovsmc CSV "
                         "has the thruster forces u1..uN after tau_psi")
    expected = list(range(1, len(numbers) + 1))
    if numbers != expected:
        gap = next(k for k, n in zip(expected, numbers) if k != n)
        raise InputError(f"{path}:1: malformed header: thruster columns "
                         f"{', '.join(f'u{n}' for n in numbers)}, no column 'u{gap}' (the "
                         f"thrusters are u1..uN without a gap)")
    return [f"u{k}" for k in expected]


class Run:
    """One run's CSV; run['x_hat'] is a column by its header name."""

    def __init__(self, path, np, metrics):
        self.path = path
        try:
            f = open(path, "r", encoding="utf-8")
        except FileNotFoundError:
            raise InputError(f"{path}: no such file ({PAPER_HINT})")
        except OSError as e:
            raise InputError(f"{path}: cannot read: {e.strerror}")
        with f:
            header, self.thrusters = _header(f, path)
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    a = np.loadtxt(f, delimiter=",", dtype=np.float64, ndmin=2)
            except UnicodeDecodeError:
                raise InputError(f"{path}: not UTF-8 text")
            except ValueError as e:
                raise InputError(_loadtxt_message(path, str(e), header))
        if a.shape[0] == 0:
            raise InputError(f"{path}: malformed: no data rows after the header")
        if a.shape[1] != len(header):
            raise InputError(f"{path}:2: malformed: {a.shape[1]} columns, expected "
                             f"{len(header)}")
        if a.shape[0] < 2:
            raise InputError(f"{path}: malformed: one data row, need at least 2")
        self.col = {h: i for i, h in enumerate(header)}
        names = COLUMNS + self.thrusters
        bad = ~np.isfinite(a[:, [self.col[c] for c in names]])
        if bad.any():
            r, k = np.argwhere(bad)[0]
            raise InputError(f"{path}:{r + 2}: malformed: column '{names[k]}' is not finite")
        t = a[:, self.col["t"]]
        if t[0] != 0.0 or not (np.diff(t) > 0).all():
            raise InputError(f"{path}: malformed: t must start at 0 and increase")
        tolerance = 1e-9 * max(1.0, metrics.duration) + 0.5 * metrics.log_interval
        if abs(t[-1] - metrics.duration) > tolerance:
            raise InputError(f"{path}: ends at t = {fmt(t[-1])} s but {metrics.path} says "
                             f"duration = {fmt(metrics.duration)} s (stale or partial file?)")
        self.a = a
        self.t = t

    def __getitem__(self, name):
        return self.a[:, self.col[name]]


class Vehicle:
    """The thrusters of a `rovsmc paper` output: the CSVs' force columns u1..uN (the same in
    every run) and, when metrics.json has a "vehicle" object (the form of `rovsmc vehicle
    --json`: "name", and "thrusters", a list of N objects with "name", "max_forward" and
    "max_backward" [N]), the vehicle's name, its thrusters' names and force limits; a string
    instead (the scenario's `vehicle:`, a name or a path) names the vehicle only.

    .paper: the runs are of the paper's POLARIS (N = 5 and, if the vehicle is named, named
    polaris), for which the figures and the claims are the paper's."""

    def __init__(self, columns, name=None, labels=None, limits=None):
        self.columns = columns
        self.count = len(columns)
        self.name = name
        self.labels = labels or list(columns)
        self.limits = limits   # [(max_backward, max_forward)] per thruster [N], or None
        self.paper = self.count == PAPER_THRUSTERS and name in (None, PAPER_VEHICLE)

    @classmethod
    def read(cls, metrics, columns):
        v = metrics.data.get("vehicle")
        if v is None:
            return cls(columns)
        if isinstance(v, str):   # the scenario's `vehicle:`, a name or a file path
            return cls(columns, os.path.splitext(os.path.basename(v))[0])
        where = f"{metrics.path}: malformed: vehicle"
        if not isinstance(v, dict):
            raise InputError(f"{where} is not an object")
        name = v.get("name")
        if name is not None and not isinstance(name, str):
            raise InputError(f"{where}.name is {json.dumps(name)}, expected a string")
        thrusters = v.get("thrusters")
        if thrusters is None:
            return cls(columns, name)
        if not isinstance(thrusters, list) or len(thrusters) != len(columns):
            raise InputError(f"{where}.thrusters must be a list of {len(columns)} objects, one "
                             f"per thruster column {columns[0]}..{columns[-1]} of the CSVs")
        labels, limits = [], []
        for k, t in enumerate(thrusters):
            at = f"{where}.thrusters[{k}]"
            if not isinstance(t, dict):
                raise InputError(f"{at} is not an object")
            label = t.get("name", columns[k])
            if not isinstance(label, str):
                raise InputError(f"{at}.name is {json.dumps(label)}, expected a string")
            labels.append(label)
            lo, hi = t.get("max_backward"), t.get("max_forward")
            if lo is None and hi is None:
                limits.append(None)
                continue
            if not (is_number(lo) and is_number(hi) and lo < 0 < hi):
                raise InputError(f"{at}: max_backward {json.dumps(lo)} and max_forward "
                                 f"{json.dumps(hi)} must be numbers, max_backward < 0 < "
                                 "max_forward")
            limits.append((float(lo), float(hi)))
        return cls(columns, name, labels, limits if any(limits) else None)


def load_paper(dirpath, np):
    """(Metrics, {run: Run}) of a `rovsmc paper` output directory; metrics.vehicle is the
    runs' Vehicle."""
    metrics = Metrics(os.path.join(dirpath, "metrics.json"))
    runs = {run: Run(os.path.join(dirpath, "data", run + ".csv"), np, metrics) for run in RUNS}
    metrics.vehicle = one_vehicle(metrics, runs)
    return metrics, runs


def one_vehicle(metrics, runs):
    """The Vehicle of `runs` ({name: Run}): the thruster columns must be the same in every run
    and those of metric_schema's per-thruster metrics."""
    first = next(iter(runs.values()))
    for r in runs.values():
        if r.thrusters != first.thrusters:
            raise InputError(f"{r.path}:1: thruster columns u1..u{len(r.thrusters)}, but "
                             f"{first.path} has u1..u{len(first.thrusters)}: the runs are "
                             "not of one vehicle")
    for name, e in (metrics.schema or {}).items():
        if e["shape"] == "per_thruster" and e["components"] != first.thrusters:
            raise InputError(f"{metrics.path}: metric_schema: {name} has the components "
                             f"{', '.join(e['components'])}, but the CSVs' thruster columns "
                             f"are {', '.join(first.thrusters)} (stale file?)")
    return Vehicle.read(metrics, first.thrusters)


RUN_HINT = "run `rovsmc run --out DIR` first"


def is_run_output(dirpath):
    """Whether DIR is laid out as `rovsmc run` writes it (DIR/metrics.json and DIR/NAME.csv)
    rather than as `rovsmc paper` does (DIR/data/*.csv)."""
    return (not os.path.isdir(os.path.join(dirpath, "data"))
            and os.path.isfile(os.path.join(dirpath, "metrics.json")))


def load_run(dirpath, np):
    """(Metrics, {run: Run}) of a `rovsmc run` output directory: every controller of
    metrics.json that completed (a diverged or interrupted one has only NAME.partial.csv), in
    metrics.json's order; metrics.vehicle is the runs' Vehicle."""
    path = os.path.join(dirpath, "metrics.json")
    metrics = Metrics(path, runs=())
    controllers = metrics.data.get("controllers")
    if not isinstance(controllers, dict) or not controllers:
        raise InputError(f"{path}: malformed: no controllers ({RUN_HINT})")
    names = [n for n, c in controllers.items() if isinstance(c, dict) and c.get("status") == "ok"]
    if not names:
        raise InputError(f"{path}: no controller completed ({', '.join(controllers)}: "
                         "diverged or interrupted), nothing to plot")
    for n in names:
        metrics.run_checks(n)
    runs = {n: Run(os.path.join(dirpath, n + ".csv"), np, metrics) for n in names}
    metrics.vehicle = one_vehicle(metrics, runs)
    return metrics, runs


# ---------------------------------------------------------------------------------------------
# rovsmc study: runs.csv and summary.json

STUDY_HINT = "run `rovsmc study FILE --out DIR` first"


class StudyRow(dict):
    """One row of runs.csv, keyed by the header's names; .line is its line in the file."""

    def __init__(self, values, line):
        super().__init__(values)
        self.line = line


def load_study(dirpath):
    """(path of runs.csv, its header's names, its rows as dicts keyed by them, summary.json)
    of a study."""
    path = os.path.join(dirpath, "runs.csv")
    text = _read_text(path, STUDY_HINT)
    reader = csv.reader(text.splitlines())
    header = next(reader, None)
    if not header or "controller" not in header or "status" not in header:
        raise InputError(f"{path}:1: malformed header: needs the columns 'controller' and "
                         "'status'")
    rows = []
    for line, fields in enumerate(reader, start=2):
        if len(fields) != len(header):
            raise ColumnMismatch(f"{path}:{line}: the row has {len(fields)} fields, "
                             f"the header {len(header)} columns (every row of a runs.csv has the "
                             "header's columns; per-thruster columns of a vehicle with fewer "
                             "thrusters than the study's largest are empty, not missing)")
        rows.append(StudyRow(zip(header, fields), line))
    summary = read_json(os.path.join(dirpath, "summary.json"), STUDY_HINT)
    for key in ("study", "samples", "controllers"):
        if key not in summary:
            raise InputError(f"{os.path.join(dirpath, 'summary.json')}: malformed: missing key "
                             f"{key}")
    return path, header, rows, summary


def study_number(path, row, column):
    """A number of a runs.csv row by column name."""
    if column not in row:
        raise ColumnMismatch(f"{path}:1: no column '{column}'")
    try:
        return float(row[column])
    except ValueError:
        raise InputError(f"{path}:{row.line}: malformed: column '{column}' is "
                         f"{row[column]!r}, not a number")


# ---------------------------------------------------------------------------------------------
# Output

def _mode():
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def atomic_write(path, writer):
    """writer(tmp_path) writes the content; it is renamed to path when complete."""
    directory = os.path.dirname(path) or "."
    try:
        fd, tmp = tempfile.mkstemp(dir=directory, prefix="." + os.path.basename(path) + ".",
                                   suffix=".tmp")
        os.close(fd)
    except OSError as e:
        raise OutputError(f"{path}: cannot write: {e.strerror}")
    try:
        writer(tmp)
        os.chmod(tmp, _mode())
        os.replace(tmp, path)
    except OSError as e:
        remove(tmp)
        raise OutputError(f"{path}: cannot write: {e.strerror}")
    except BaseException:
        remove(tmp)
        raise


def write_text(path, text):
    def write(p):
        with open(p, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
    atomic_write(path, write)


def remove(path):
    try:
        os.remove(path)
    except OSError:
        pass


def make_dir(path):
    try:
        os.makedirs(path, exist_ok=True)
    except OSError as e:
        raise OutputError(f"{path}: cannot create directory: {e.strerror}")
