#!/usr/bin/env python3
"""Figures 3-19 and the claims report of Wang, Gu, Gao, Zhu, from the output of `rovsmc paper`.

Usage: rovsmc_plot.py DIR [--figures-only] [--quiet]

Reads DIR/metrics.json and DIR/data/<run>.csv for the six runs antsmc, ntsmc, smc (sgn
switching) and antsmc_bl, ntsmc_bl, smc_bl (boundary layer, eq. 65). Writes
DIR/figures/figNN.png and figNN.svg (NN = 03..19) and, unless --figures-only, DIR/report.md.
Every file is written to a temporary in the same directory and renamed into place. The same
input gives byte-identical output.

Exit status: 0 ok; 1 an output cannot be written; 2 bad input (usage, missing or malformed file,
numpy/matplotlib missing).

Only the standard library, numpy and matplotlib (Debian: python3-matplotlib) are used.
"""

import argparse
import json
import math
import os
import sys
import tempfile
import warnings

PROG = "rovsmc_plot"
EXIT_OK, EXIT_OUTPUT, EXIT_INPUT = 0, 1, 2

HEADER = (
    "t,x,y,z,psi,u,v,w,r,x_hat,y_hat,z_hat,psi_hat,u_hat,v_hat,w_hat,r_hat,x_d,y_d,z_d,psi_d,"
    "tau_x,tau_y,tau_z,tau_psi,u1,u2,u3,u4,u5,s_x,s_y,s_z,s_psi,K_x,K_y,K_z,K_psi,"
    "gamma2_x,gamma2_y,gamma2_z,gamma2_psi"
).split(",")

# Appended by `rovsmc run` when the scenario has a sensor: the measured position.
MEASURED = ["x_meas", "y_meas", "z_meas", "psi_meas"]

CONTROLLERS = ["antsmc", "ntsmc", "smc"]
BL_RUNS = [c + "_bl" for c in CONTROLLERS]
RUNS = CONTROLLERS + BL_RUNS
NAME = {"antsmc": "ANTSMC", "ntsmc": "NTSMC", "smc": "SMC"}
# Okabe-Ito colours (colour-blind safe), one per controller, the same in every figure.
COLOR = {"antsmc": "#0072B2", "ntsmc": "#D55E00", "smc": "#009E73"}
# Styles: real (plant) signal = controller colour, solid; estimate = black, dashed;
# reference eta_d = black, dotted.
REAL = dict(linestyle="-", linewidth=1.5)
EST = dict(color="black", linestyle=(0, (3.5, 2.5)), linewidth=0.9)
# Where the three controllers are overlaid (tracking), a width/dash per controller as well, so
# that curves lying on top of each other stay distinguishable (and in black and white).
OVERLAY = {"antsmc": dict(linestyle="-", linewidth=2.6, zorder=2),
           "ntsmc": dict(linestyle=(0, (5, 2)), linewidth=1.4, zorder=3),
           "smc": dict(linestyle="-", linewidth=1.1, zorder=4)}
REF = dict(color="black", linestyle=(0, (1, 1.3)), linewidth=1.5)

DOF = ["x", "y", "z", "psi"]
DOF_TEX = {"x": "x", "y": "y", "z": "z", "psi": r"\psi"}
DOF_SYMBOL = {"x": "x", "y": "y", "z": "z", "psi": "ψ"}
DOF_UNIT = {"x": "m", "y": "m", "z": "m", "psi": "rad"}
NU = ["u", "v", "w", "r"]
NU_UNIT = {"u": "m/s", "v": "m/s", "w": "m/s", "r": "rad/s"}
THRUSTERS = ["u1", "u2", "u3", "u4", "u5"]

# Shared with the C++ claims tests: keep these exactly.
OBSERVER_POSITION_LIMIT = 0.1   # s, claim (a)
VELOCITY_ERROR_LIMIT = 0.05     # claim (b): a quarter of the initial 0.2 error
VELOCITY_FROM = 1.0             # s, claim (b)
SMOOTH_WINDOW = 2.0             # s, claim (c)
FASTER_FACTOR = 0.5             # claim (d)
GAIN_WINDOW = 20.0              # s, claim (e)
GAIN_TOLERANCE = 0.02           # claim (e), fraction of the peak
EFFORT_FACTOR = 10.0            # claim (f)
BL_RMS_TOLERANCE = 0.30         # claim (g)

DPI = 150
ZOOM_LENGTH = 0.5               # s, chattering windows
ZOOM_START = 30.0               # s, preferred start of the chattering windows (u1-u4)
U5_ZOOM_LENGTH = 2.0            # s, the u5 window (placed where the sgn runs chatter most)

HOLDS, FAILS = "holds", "does not hold"


class InputError(Exception):
    pass


class OutputError(Exception):
    pass


# ---------------------------------------------------------------------------------------------
# Formatting

def fmt(v):
    """The one number format of report.md: 4 significant digits, null as an em dash."""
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


def pct(v):
    return "—" if v is None else fmt(100.0 * v) + " %"


def mark(ok):
    return "✓" if ok else "✗"


def verdict(ok):
    return HOLDS if ok else FAILS


def cell(c):
    """A table cell: a '|' inside it (|x| in a criterion) must not end the cell."""
    return str(c).replace("|", "\\|")


def table(header, rows):
    out = ["| " + " | ".join(cell(c) for c in header) + " |",
           "|" + "|".join(["---"] * len(header)) + "|"]
    for r in rows:
        out.append("| " + " | ".join(cell(c) for c in r) + " |")
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------
# Input

def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


class Metrics:
    def __init__(self, path):
        self.path = path
        try:
            with open(path, "r", encoding="utf-8") as f:
                text = f.read()
        except FileNotFoundError:
            raise InputError(f"{path}: no such file (run `rovsmc paper --out DIR` first)")
        except OSError as e:
            raise InputError(f"{path}: cannot read: {e.strerror}")
        except UnicodeDecodeError:
            raise InputError(f"{path}: not UTF-8 text")
        try:
            self.data = json.loads(text)
        except json.JSONDecodeError as e:
            raise InputError(f"{path}:{e.lineno}:{e.colno}: malformed JSON: {e.msg}")
        if not isinstance(self.data, dict):
            raise InputError(f"{path}: malformed: the top level is not an object")
        s = self.get("settings")
        self.duration = self.number("settings", "duration")
        self.step = self.number("settings", "step")
        self.log_interval = self.number("settings", "log_interval")
        self.settling = self.number("settings", "settling_time")
        self.band = self.number("settings", "convergence_band")
        self.observer_band = self.number("settings", "observer_convergence_band")
        if not (self.duration > 0 and self.log_interval > 0 and 0 <= self.settling < self.duration):
            raise InputError(f"{path}: settings: inconsistent duration/log_interval/settling_time")
        self.settings = s
        for run in RUNS:
            self.run_checks(run)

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
        c = self.get("controllers", run)
        if not isinstance(c, dict):
            raise InputError(f"{self.path}: malformed: controllers.{run} is not an object")
        status = self.get("controllers", run, "status")
        if status != "ok":
            raise InputError(f"{self.path}: controllers.{run}.status is {json.dumps(status)}: "
                             f"the run did not complete, nothing to plot")
        self.number("controllers", run, "simulated_time")
        for key in ("tracking_rms", "tracking_max", "convergence_time",
                    "observer_convergence_time", "velocity_estimate_rms", "tau_total_variation",
                    "final_gain", "final_gamma2"):
            for d in self.components(key):
                self.number("controllers", run, key, d, nullable=True)
        for key in ("thrust_total_variation", "command_total_variation"):
            for u in THRUSTERS:
                self.number("controllers", run, key, u, nullable=True)
        for key in ("control_energy", "saturation_fraction"):
            self.number("controllers", run, key, nullable=True)

    def components(self, key):
        """The names of per-DOF metric `key`'s values (x,y,z,psi or u,v,w,r), from metrics.json's
        metric_schema (the C++ metric list)."""
        for m in self.data.get("metric_schema", []):
            if isinstance(m, dict) and m.get("name") == key:
                return m.get("components", DOF)
        return DOF

    def c(self, run, key, sub=None):
        v = self.data["controllers"][run][key]
        return v if sub is None else v[sub]

    def boundary_layer(self):
        for keys in (("boundary_layer",), ("settings", "boundary_layer")):
            v = self.data
            for k in keys:
                v = v.get(k) if isinstance(v, dict) else None
            if is_number(v):
                return float(v)
        return None


def _loadtxt_message(path, msg, header=HEADER):
    """numpy.loadtxt's error as 'FILE:LINE: ...' (its conversion errors count data rows from
    0 and columns from 1; its column-count errors count rows from 1)."""
    import re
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


class Run:
    def __init__(self, path, np, metrics):
        self.path = path
        try:
            f = open(path, "r", encoding="utf-8")
        except FileNotFoundError:
            raise InputError(f"{path}: no such file (run `rovsmc paper --out DIR` first)")
        except OSError as e:
            raise InputError(f"{path}: cannot read: {e.strerror}")
        with f:
            try:
                header = f.readline().rstrip("\r\n").split(",")
            except UnicodeDecodeError:
                raise InputError(f"{path}: not UTF-8 text")
            if header == HEADER + MEASURED:  # a run with a sensor: the readings appended
                pass
            elif header != HEADER:
                if len(header) != len(HEADER):
                    raise InputError(f"{path}:1: malformed header: {len(header)} columns, "
                                     f"expected the {len(HEADER)} of the rovsmc CSV")
                i = next(i for i, (a, b) in enumerate(zip(header, HEADER)) if a != b)
                raise InputError(f"{path}:1: malformed header: column {i + 1} is "
                                 f"'{header[i]}', expected '{HEADER[i]}'")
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
        bad = ~np.isfinite(a)
        if bad.any():
            r, col = np.argwhere(bad)[0]
            raise InputError(f"{path}:{r + 2}: malformed: column '{header[col]}' is not finite")
        t = a[:, 0]
        if t[0] != 0.0 or not (np.diff(t) > 0).all():
            raise InputError(f"{path}: malformed: t must start at 0 and increase")
        tolerance = 1e-9 * max(1.0, metrics.duration) + 0.5 * metrics.log_interval
        if abs(t[-1] - metrics.duration) > tolerance:
            raise InputError(f"{path}: ends at t = {fmt(t[-1])} s but {metrics.path} says "
                             f"duration = {fmt(metrics.duration)} s (stale or partial file?)")
        self.a = a
        self.t = t
        self.col = {h: i for i, h in enumerate(header)}

    def __getitem__(self, name):
        return self.a[:, self.col[name]]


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
        _remove(tmp)
        raise OutputError(f"{path}: cannot write: {e.strerror}")
    except BaseException:
        _remove(tmp)
        raise


def _remove(path):
    try:
        os.remove(path)
    except OSError:
        pass


def make_dir(path):
    try:
        os.makedirs(path, exist_ok=True)
    except OSError as e:
        raise OutputError(f"{path}: cannot create directory: {e.strerror}")


# ---------------------------------------------------------------------------------------------
# Figures

class Plotter:
    def __init__(self, np, plt, mpl, dirpath, metrics, runs, quiet):
        self.np, self.plt, self.mpl = np, plt, mpl
        self.figdir = os.path.join(dirpath, "figures")
        self.m = metrics
        self.runs = runs
        self.quiet = quiet
        T = metrics.duration
        length = min(ZOOM_LENGTH, 0.2 * T)
        start = ZOOM_START if T >= ZOOM_START + length else max(0.0, 0.6 * T)
        self.zoom = (start, min(start + length, T))
        self.zoom5 = self.strongest_window([runs[n] for n in CONTROLLERS], "u5", U5_ZOOM_LENGTH)

    def strongest_window(self, runs, ch, length):
        """The window of the given length after settling (start on a 0.5 s grid) where the
        summed total variation of channel ch over the runs is largest: the vertical thruster
        chatters in bursts of a few seconds, a fixed short window may miss them."""
        np = self.np
        S, T = self.m.settling, self.m.duration
        length = min(length, T - S)
        starts = np.arange(S, T - length + 1e-9, 0.5)
        if len(starts) == 0:
            return (S, T)
        score = np.zeros(len(starts))
        for r in runs:
            c = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(r[ch])))])
            i0 = np.searchsorted(r.t, starts - 1e-12)
            i1 = np.searchsorted(r.t, starts + length + 1e-12, side="right") - 1
            score += c[np.maximum(i1, i0)] - c[i0]
        k = int(np.argmax(score))
        return (float(starts[k]), float(starts[k] + length))

    # -- helpers ----------------------------------------------------------------------------

    def decimate(self, t, y, buckets=1500):
        """Min/max decimation per bucket (keeps the first, last, min and max sample of each):
        the drawn envelope is the same as with every sample, the files are small."""
        np = self.np
        n = len(t)
        if n <= 4 * buckets:
            return t, y
        b = int(math.ceil(n / buckets))
        m = n // b
        base = np.arange(m) * b
        Y = y[:m * b].reshape(m, b)
        idx = np.concatenate([base, base + b - 1, base + Y.argmin(axis=1),
                              base + Y.argmax(axis=1), np.arange(m * b, n)])
        idx = np.unique(idx)
        return t[idx], y[idx]

    def window(self, run, t0, t1):
        t = run.t
        return (t >= t0 - 1e-12) & (t <= t1 + 1e-12)

    def figure(self, number, title, width, height, legend_handles=None, ncol=None):
        fig = self.plt.figure(figsize=(width, height), dpi=DPI, layout="constrained")
        band = 0.42 + (0.32 if legend_handles else 0.0)
        fig.get_layout_engine().set(rect=(0, 0, 1, 1 - band / height), h_pad=0.04, w_pad=0.04)
        fig.text(0.5, 1 - 0.08 / height, f"Fig. {number} — {title}", ha="center", va="top",
                 fontsize=12.5, fontweight="bold")
        if legend_handles:
            fig.legend(handles=legend_handles, loc="upper center", ncol=ncol or len(legend_handles),
                       bbox_to_anchor=(0.5, 1 - 0.40 / height), frameon=False, fontsize=9.5,
                       handlelength=3.0)
        return fig

    def line(self, label, **style):
        return self.mpl.lines.Line2D([], [], label=label, **style)

    def save(self, fig, number):
        base = os.path.join(self.figdir, f"fig{number:02d}")
        atomic_write(base + ".png", lambda p: fig.savefig(p, format="png", dpi=DPI,
                                                          metadata={"Software": None}))
        fig.set_layout_engine("none")   # keep the layout of the PNG draw; saves a second solve
        atomic_write(base + ".svg", lambda p: fig.savefig(p, format="svg", dpi=DPI,
                                                          metadata={"Date": None}))
        self.plt.close(fig)
        return f"wrote {base}.png, {base}.svg"

    def finish_time_axis(self, ax, t0, t1, xlabel=True):
        ax.set_xlim(t0, t1)
        if xlabel:
            ax.set_xlabel("t [s]")

    # -- Figs. 3-5: positions ---------------------------------------------------------------

    def positions(self, number, name):
        run = self.runs[name]
        T = self.m.duration
        zoom_t = min(0.1, T)
        handles = [self.line(f"real η ({NAME[name]})", color=COLOR[name], **REAL),
                   self.line("estimated η̂ (observer)", **EST),
                   self.line(f"inset: observer_convergence_time (|η − η̂| < "
                             f"{fmt(self.m.observer_band)} from then on)", color="0.45",
                             linewidth=0.8)]
        fig = self.figure(number, f"Real and estimated position, output feedback {NAME[name]}",
                          12, 7.6, handles)
        axes = fig.subplots(2, 2)
        for ax, d in zip(axes.flat, DOF):
            y, yh = run[d], run[d + "_hat"]
            for sig, style in ((y, dict(color=COLOR[name], **REAL)), (yh, EST)):
                tt, yy = self.decimate(run.t, sig)
                ax.plot(tt, yy, **style)
            self.finish_time_axis(ax, 0, T)
            ax.set_ylabel(f"${DOF_TEX[d]}$ [{DOF_UNIT[d]}]")
            ax.set_title(f"${DOF_TEX[d]}$ and $\\hat{{{DOF_TEX[d]}}}$")
            # Leave the lower right of the axes free for the inset (with its tick labels and
            # title): the second half of the run must lie in the upper 40 %.
            late = run.t >= 0.5 * T
            lo = min(y[late].min(), yh[late].min())
            top_all = max(y.max(), yh.max())
            bot_all = min(y.min(), yh.min())
            span = max(top_all - bot_all, 1e-6)
            top = top_all + 0.06 * span
            f = 0.6
            bottom = min(bot_all - 0.06 * span, (lo - 0.04 * span - f * top) / (1 - f))
            ax.set_ylim(bottom, top)
            ins = ax.inset_axes([0.50, 0.14, 0.47, 0.33])
            w = self.window(run, 0, zoom_t)
            ins.plot(run.t[w], y[w], color=COLOR[name], **REAL)
            ins.plot(run.t[w], yh[w], **EST)
            ins.set_xlim(0, zoom_t)
            tc = self.m.c(name, "observer_convergence_time", d)
            if tc is not None and tc <= zoom_t:
                ins.axvline(tc, color="0.45", linewidth=0.8, linestyle="-")
                ins.text(tc, 0.95, f" {tc:.3g} s", transform=ins.get_xaxis_transform(),
                         fontsize=7, va="top", ha="left", color="0.25")
            ins.set_title(f"zoom: first {zoom_t:g} s", fontsize=7.5, pad=2)
            ins.tick_params(labelsize=7)
            ins.grid(True, alpha=0.3)
            ins.set_facecolor("white")
        return self.save(fig, number)

    # -- Figs. 6-8: velocities --------------------------------------------------------------

    def velocities(self, number, name):
        run = self.runs[name]
        T = self.m.duration
        z1 = min(2.0, T)
        handles = [self.line(f"real ν ({NAME[name]})", color=COLOR[name], **REAL),
                   self.line("estimated ν̂ (observer)", **EST),
                   self.line(f"±{fmt(VELOCITY_ERROR_LIMIT)} around ν (claim b)", color="0.6",
                             linewidth=0.8, linestyle="-")]
        fig = self.figure(number, f"Real and estimated velocity, output feedback {NAME[name]}",
                          12, 9.6, handles)
        axes = fig.subplots(4, 2, gridspec_kw=dict(width_ratios=[1.6, 1]))
        for row, v in enumerate(NU):
            y, yh = run[v], run[v + "_hat"]
            ax, az = axes[row]
            for sig, style in ((y, dict(color=COLOR[name], **REAL)), (yh, EST)):
                tt, yy = self.decimate(run.t, sig)
                ax.plot(tt, yy, **style)
            ax.axvspan(0, z1, color="0.85", zorder=0, linewidth=0)
            self.finish_time_axis(ax, 0, T, xlabel=(row == 3))
            ax.set_ylabel(f"${v}$ [{NU_UNIT[v]}]")
            ax.set_title(f"${v}$ and $\\hat{{{v}}}$, whole run (grey: zoomed at right)")
            w = self.window(run, 0, z1)
            az.fill_between(run.t[w], y[w] - VELOCITY_ERROR_LIMIT, y[w] + VELOCITY_ERROR_LIMIT,
                            color="0.9", linewidth=0)
            az.plot(run.t[w], y[w] - VELOCITY_ERROR_LIMIT, color="0.6", linewidth=0.8)
            az.plot(run.t[w], y[w] + VELOCITY_ERROR_LIMIT, color="0.6", linewidth=0.8)
            az.plot(run.t[w], y[w], color=COLOR[name], **REAL)
            az.plot(run.t[w], yh[w], **EST)
            self.finish_time_axis(az, 0, z1, xlabel=(row == 3))
            az.set_title(f"zoom: first {z1:g} s")
        return self.save(fig, number)

    # -- Figs. 9, 15: tracking --------------------------------------------------------------

    def tracking(self, number, names, title):
        np = self.np
        T = self.m.duration
        S = self.m.settling
        band = self.m.band
        handles = [self.line("reference $\\eta_d$", **REF)]
        handles += [self.line(NAME[n.replace("_bl", "")], color=COLOR[n.replace("_bl", "")],
                              **OVERLAY[n.replace("_bl", "")]) for n in names]
        handles.append(self.line(f"convergence band ±{fmt(band)}", color="0.5", linewidth=0.8,
                                 linestyle=(0, (5, 3))))
        fig = self.figure(number, title, 12, 10.0, handles)
        axes = fig.subplots(4, 2, gridspec_kw=dict(width_ratios=[1, 1]))
        # Common error scale: 2.5 x the largest error after settling, at least 2 bands.
        emax = 0.0
        for n in names:
            r = self.runs[n]
            late = r.t >= S
            for d in DOF:
                emax = max(emax, float(np.abs(r[d][late] - r[d + "_d"][late]).max()))
        elim = max(2.5 * emax, 2.0 * band)
        for row, d in enumerate(DOF):
            ax, ae = axes[row]
            ref = self.runs[names[0]]
            for n in names:
                r = self.runs[n]
                c = n.replace("_bl", "")
                tt, yy = self.decimate(r.t, r[d])
                ax.plot(tt, yy, color=COLOR[c], **OVERLAY[c])
                tt, ee = self.decimate(r.t, r[d] - r[d + "_d"])
                ae.plot(tt, ee, color=COLOR[c], **OVERLAY[c])
                tc = self.m.c(n, "convergence_time", d)
                if tc is not None:
                    level = {"antsmc": 0.9, "ntsmc": 0.76, "smc": 0.62}[c]
                    ae.plot([tc], [level * elim], marker="v", color=COLOR[c], markersize=7,
                            markeredgecolor="white", markeredgewidth=0.5, zorder=6,
                            linestyle="none")
            tt, yy = self.decimate(ref.t, ref[d + "_d"])
            ax.plot(tt, yy, **REF)
            self.finish_time_axis(ax, 0, T, xlabel=(row == 3))
            ax.set_ylabel(f"${DOF_TEX[d]}$ [{DOF_UNIT[d]}]")
            ax.set_title(f"${DOF_TEX[d]}$ against ${DOF_TEX[d]}_d$")
            for s in (-band, band):
                ae.axhline(s, color="0.5", linewidth=0.8, linestyle=(0, (5, 3)))
            ae.axhline(0, color="0.75", linewidth=0.6)
            ae.set_ylim(-elim, elim)
            self.finish_time_axis(ae, 0, T, xlabel=(row == 3))
            ae.set_ylabel(f"$e_{{{DOF_TEX[d]}}}$ [{DOF_UNIT[d]}]")
            ae.set_title(f"tracking error $e_{{{DOF_TEX[d]}}} = {DOF_TEX[d]} - {DOF_TEX[d]}_d$ "
                         "(clipped; ▼ convergence_time)")
        return self.save(fig, number)

    # -- Fig. 10: adaptive gains ------------------------------------------------------------

    def gains(self, number, name):
        np = self.np
        run = self.runs[name]
        T = self.m.duration
        S = self.m.settling
        handles = [self.line(f"$\\hat K$ ({NAME[name]})", color=COLOR[name], **REAL),
                   self.line(f"$\\hat\\gamma_2$ ({NAME[name]})", color="#CC79A7", **REAL)]
        fig = self.figure(number, f"Estimated parameters of {NAME[name]}: "
                          "adaptive gains $\\hat K$ and $\\hat\\gamma_2$", 12, 9.6, handles)
        axes = fig.subplots(4, 2)
        kunit = {"x": "m/s²", "y": "m/s²", "z": "m/s²", "psi": "rad/s²"}
        gunit = {"x": "N", "y": "N", "z": "N", "psi": "N·m"}
        for row, d in enumerate(DOF):
            ak, ag = axes[row]
            for ax, key, color, unit, sub in (
                    (ak, "K_" + d, COLOR[name], kunit[d], f"\\hat K_{{{DOF_TEX[d]}}}"),
                    (ag, "gamma2_" + d, "#CC79A7", gunit[d], f"\\hat\\gamma_{{2,{DOF_TEX[d]}}}")):
                y = run[key]
                tt, yy = self.decimate(run.t, y)
                ax.plot(tt, yy, color=color, **REAL)
                self.finish_time_axis(ax, 0, T, xlabel=(row == 3))
                ax.set_ylabel(f"${sub}$ [{unit}]")
                ax.set_title(f"${sub}$")
                late = run.t >= S
                lo, hi = float(y[late].min()), float(y[late].max())
                peak = float(np.abs(y).max())
                # An inset with its own scale after settling if the settled part is flat on the
                # full scale (K decays from its peak to a small constant).
                if peak > 0 and (hi - lo) < 0.2 * peak and hi < 0.6 * peak:
                    ins = ax.inset_axes([0.42, 0.38, 0.55, 0.52])
                    tt, yy = self.decimate(run.t[late], y[late], 800)
                    ins.plot(tt, yy, color=color, linewidth=1.0)
                    ins.set_xlim(S, T)
                    pad = max(hi - lo, 1e-3 * max(abs(hi), 1e-9))
                    ins.set_ylim(lo - 0.6 * pad, hi + 0.6 * pad)
                    ins.set_title(f"after settling, t ≥ {fmt(S)} s (own scale)", fontsize=7.5,
                                  pad=2)
                    ins.tick_params(labelsize=7)
                    ins.grid(True, alpha=0.3)
                    ins.set_facecolor("white")
                    ins.yaxis.get_major_formatter().set_useOffset(False)
                else:
                    ax.yaxis.get_major_formatter().set_useOffset(False)
        return self.save(fig, number)

    # -- Figs. 11-13, 16-18: thruster forces u1-u4 ------------------------------------------

    def zoom_spans(self, names, channels, window):
        """Per channel, one vertical span for the zoom panels of all controllers of a set, so
        that the amplitudes compare across figures of the set."""
        np = self.np
        t0, t1 = window
        spans = {}
        for ch in channels:
            p = 0.0
            for n in names:
                r = self.runs[n]
                w = self.window(r, t0, t1)
                p = max(p, float(np.ptp(r[ch][w])))
            spans[ch] = max(1.2 * p, 1e-3)
        return spans

    def zoom_panel(self, az, run, ch, color, span, title, xlabel, window):
        np = self.np
        t0, t1 = window
        w = self.window(run, t0, t1)
        y = run[ch][w]
        az.plot(run.t[w], y, color=color, linewidth=1.0)
        mid = 0.5 * (float(y.max()) + float(y.min()))
        az.set_ylim(mid - 0.5 * span, mid + 0.5 * span)
        az.set_xlim(t0, t1)
        az.yaxis.get_major_formatter().set_useOffset(False)
        az.text(0.02, 0.04, f"peak-to-peak {fmt(np.ptp(y))} N", transform=az.transAxes,
                fontsize=7.5, ha="left", va="bottom",
                bbox=dict(boxstyle="round,pad=0.2", facecolor="white", edgecolor="0.7",
                          alpha=0.9))
        az.set_title(title)
        if xlabel:
            az.set_xlabel("t [s]")

    def thrusters(self, number, name, set_names, title):
        run = self.runs[name]
        c = name.replace("_bl", "")
        T = self.m.duration
        t0, t1 = self.zoom
        spans = self.zoom_spans(set_names, THRUSTERS[:4], self.zoom)
        handles = [self.line(f"{NAME[c]}: actual (lagged) thruster force", color=COLOR[c], **REAL)]
        fig = self.figure(number, title, 12, 9.6, handles)
        axes = fig.subplots(4, 2, gridspec_kw=dict(width_ratios=[1.6, 1]))
        for row, ch in enumerate(THRUSTERS[:4]):
            ax, az = axes[row]
            tt, yy = self.decimate(run.t, run[ch])
            ax.plot(tt, yy, color=COLOR[c], linewidth=0.9)
            ax.axvspan(t0, t1, color="0.8", zorder=0, linewidth=0)
            self.finish_time_axis(ax, 0, T, xlabel=(row == 3))
            ax.set_ylabel(f"$u_{row + 1}$ [N]")
            ax.set_title(f"$u_{row + 1}$, whole run (grey band: zoomed at right)")
            self.zoom_panel(az, run, ch, COLOR[c], spans[ch],
                            f"zoom t = {t0:g}–{t1:g} s (span {fmt(spans[ch])} N, "
                            "same for all three)", row == 3, self.zoom)
        return self.save(fig, number)

    # -- Figs. 14, 19: u5 -------------------------------------------------------------------

    def vertical_thruster(self, number, names, title):
        T = self.m.duration
        t0, t1 = self.zoom5
        span = self.zoom_spans(names, ["u5"], self.zoom5)["u5"]
        handles = [self.line(NAME[n.replace("_bl", "")], color=COLOR[n.replace("_bl", "")], **REAL)
                   for n in names]
        fig = self.figure(number, title, 12, 7.6, handles)
        gs = fig.add_gridspec(2, 3, height_ratios=[1.25, 1])
        ax = fig.add_subplot(gs[0, :])
        # Draw the fixed-gain controllers first so that ANTSMC stays visible on top.
        for n in reversed(names):
            r = self.runs[n]
            tt, yy = self.decimate(r.t, r["u5"], 2500)
            ax.plot(tt, yy, color=COLOR[n.replace("_bl", "")], linewidth=0.9)
        ax.axvspan(t0, t1, color="0.8", zorder=0, linewidth=0)
        self.finish_time_axis(ax, 0, T)
        ax.set_ylabel("$u_5$ [N]")
        ax.set_title("$u_5$ (vertical thruster), whole run; grey band: zoomed below, the "
                     f"{fmt(t1 - t0)} s after settling where the sgn runs' $u_5$ varies most")
        for i, n in enumerate(names):
            az = fig.add_subplot(gs[1, i])
            c = n.replace("_bl", "")
            self.zoom_panel(az, self.runs[n], "u5", COLOR[c], span,
                            f"{NAME[c]}: zoom t = {t0:g}–{t1:g} s (span {fmt(span)} N)", True,
                            self.zoom5)
            if i == 0:
                az.set_ylabel("$u_5$ [N]")
        return self.save(fig, number)

    # -- all --------------------------------------------------------------------------------

    def remove_temporaries(self):
        import glob
        for number in range(3, 20):
            for ext in ("png", "svg"):
                for tmp in glob.glob(os.path.join(glob.escape(self.figdir),
                                                  f".fig{number:02d}.{ext}.*.tmp")):
                    _remove(tmp)

    def tasks(self):
        """Figs. 3-19 as (method, arguments), in order."""
        bl = "with boundary layer"
        t = []
        for i, n in enumerate(CONTROLLERS):
            t.append(("positions", (3 + i, n)))
        for i, n in enumerate(CONTROLLERS):
            t.append(("velocities", (6 + i, n)))
        t.append(("tracking", (9, CONTROLLERS, "Tracking of ANTSMC, NTSMC and SMC")))
        t.append(("gains", (10, "antsmc")))
        for i, n in enumerate(CONTROLLERS):
            t.append(("thrusters", (11 + i, n, CONTROLLERS,
                                    f"Control inputs u1–u4 of output feedback {NAME[n]}")))
        t.append(("vertical_thruster", (14, CONTROLLERS,
                                        "Control input u5 of ANTSMC, NTSMC and SMC")))
        t.append(("tracking", (15, BL_RUNS, f"Tracking of ANTSMC, NTSMC and SMC {bl}")))
        for i, n in enumerate(BL_RUNS):
            t.append(("thrusters", (16 + i, n, BL_RUNS, "Control inputs u1–u4 of output "
                                    f"feedback {NAME[CONTROLLERS[i]]} {bl}")))
        t.append(("vertical_thruster", (19, BL_RUNS,
                                        f"Control input u5 of ANTSMC, NTSMC and SMC {bl}")))
        return t

    def all(self):
        """Draws every figure. Figures are independent, so they are drawn by forked worker
        processes when there is more than one CPU (ROVSMC_PLOT_JOBS overrides the count); each
        figure's files are the same whichever process draws them."""
        global _PLOTTER
        make_dir(self.figdir)
        tasks = self.tasks()
        jobs = _jobs(len(tasks))
        if jobs > 1:
            import multiprocessing
            _PLOTTER = self
            pool = multiprocessing.get_context("fork").Pool(jobs)
            try:
                for k, message in enumerate(pool.imap(_draw, tasks)):
                    if not self.quiet:
                        print(f"{PROG}: [{k + 1}/{len(tasks)}] {message}", flush=True)
                pool.close()
            except BaseException:
                # Stop the other workers; a worker stopped while writing leaves its temporary.
                pool.terminate()
                pool.join()
                self.remove_temporaries()
                raise
            finally:
                pool.join()
                _PLOTTER = None
        else:
            for k, (name, args) in enumerate(tasks):
                message = getattr(self, name)(*args)
                if not self.quiet:
                    print(f"{PROG}: [{k + 1}/{len(tasks)}] {message}", flush=True)


_PLOTTER = None


def _draw(task):
    name, args = task
    return getattr(_PLOTTER, name)(*args)


def _jobs(n):
    env = os.environ.get("ROVSMC_PLOT_JOBS", "").strip()
    if env:
        try:
            return max(1, min(n, int(env)))
        except ValueError:
            raise InputError(f"ROVSMC_PLOT_JOBS={env!r}: not an integer")
    try:
        cpus = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cpus = os.cpu_count() or 1
    import multiprocessing
    if "fork" not in multiprocessing.get_all_start_methods():
        return 1
    return max(1, min(n, cpus, 8))


# ---------------------------------------------------------------------------------------------
# Claims

def fig_links(numbers):
    return "\n\n".join(f"![Fig. {n}](figures/fig{n:02d}.png)" for n in numbers)


class Report:
    def __init__(self, np, metrics, runs, dirpath):
        self.np = np
        self.m = metrics
        self.runs = runs
        self.dir = dirpath
        self.claims = []   # (letter, title, figures, criterion, ok)
        self.sections = []

    def add(self, letter, title, figures, claim, criterion, ok, body, embed=True):
        self.claims.append((letter, title, figures, criterion, ok))
        head = f"## ({letter}) {title}: {verdict(ok)}"
        figs = ", ".join(f"Fig. {n}" for n in figures)
        parts = [head, f"**Claim** ({figs}): {claim}", f"**Criterion:** {criterion}", body,
                 f"**Verdict: {verdict(ok)}.**"]
        parts.append(fig_links(figures) if embed else f"Figures: {figs}, shown above.")
        self.sections.append("\n\n".join(parts))

    # (a) ---------------------------------------------------------------------------------
    def observer_positions(self):
        rows, ok = [], True
        for run in RUNS:
            vals = [self.m.c(run, "observer_convergence_time", d) for d in DOF]
            good = [v is not None and v < OBSERVER_POSITION_LIMIT for v in vals]
            ok = ok and all(good)
            rows.append([f"`{run}`"] + [fmt(v) for v in vals] + [mark(all(good))])
        body = ("`observer_convergence_time` [s] from metrics.json: the time after which "
                f"|η − η̂| stays below the observer band {fmt(self.m.observer_band)}:\n\n"
                + table(["run", "x", "y", "z", "ψ", f"all < {fmt(OBSERVER_POSITION_LIMIT)} s"],
                        rows))
        self.add("a", "Observer: estimated positions converge in about 0.02 s", [3, 4, 5],
                 "the estimated positions converge to the real ones in about 0.02 s, for both "
                 "observers (ASMO of ANTSMC, SMO of NTSMC and SMC), despite disturbance and "
                 "model error.",
                 f"every run and DOF has `observer_convergence_time` < "
                 f"{fmt(OBSERVER_POSITION_LIMIT)} s (paper: about 0.02 s).", ok, body)

    # (b) ---------------------------------------------------------------------------------
    def observer_velocities(self):
        np = self.np
        rows_max, rows_t, ok = [], [], True
        for run in CONTROLLERS:
            r = self.runs[run]
            late = r.t >= VELOCITY_FROM
            mx, ts = [], []
            for v in NU:
                e = np.abs(r[v] - r[v + "_hat"])
                m = float(e[late].max()) if late.any() else None
                mx.append(m)
                above = np.nonzero(e >= VELOCITY_ERROR_LIMIT)[0]
                if len(above) == 0:
                    ts.append(0.0)
                elif above[-1] + 1 < len(e):
                    ts.append(float(r.t[above[-1] + 1]))
                else:
                    ts.append(None)
            good = [m is not None and m < VELOCITY_ERROR_LIMIT for m in mx]
            ok = ok and all(good)
            rows_max.append([f"`{run}`"] + [fmt(m) for m in mx] + [mark(all(good))])
            rows_t.append([f"`{run}`"] + [fmt(t) for t in ts]
                          + [fmt(None if any(t is None for t in ts) else max(ts))])
        body = ("Computed from `data/<run>.csv` (one sample per log interval "
                f"{fmt(self.m.log_interval)} s).\n\n"
                f"max |ν − ν̂| over t ≥ {fmt(VELOCITY_FROM)} s [m/s, m/s, m/s, rad/s]:\n\n"
                + table(["run", "u", "v", "w", "r", f"all < {fmt(VELOCITY_ERROR_LIMIT)}"], rows_max)
                + f"\n\nTime after which |ν − ν̂| stays below {fmt(VELOCITY_ERROR_LIMIT)} [s] "
                  "(paper: about 0.8 s):\n\n"
                + table(["run", "u", "v", "w", "r", "max over DOF"], rows_t))
        self.add("b", "Observer: estimated velocities converge in about 0.8 s", [6, 7, 8],
                 "the estimated velocities converge to the real ones in about 0.8 s, for both "
                 "observers, despite disturbance and model error.",
                 f"for the sgn runs, max |ν − ν̂| over t ≥ {fmt(VELOCITY_FROM)} s is below "
                 f"{fmt(VELOCITY_ERROR_LIMIT)} (a quarter of the initial error 0.2) on every DOF.",
                 ok, body)

    # (c) ---------------------------------------------------------------------------------
    def smoother_estimate(self):
        np = self.np
        S, T = self.m.settling, self.m.duration
        w2 = min(SMOOTH_WINDOW, T)
        tv0, tvs = {}, {}
        for run in CONTROLLERS:
            r = self.runs[run]
            a = r.t <= w2 + 1e-12
            b = r.t >= S - 1e-12
            tv0[run] = [float(np.abs(np.diff(r[v + "_hat"][a])).sum()) for v in NU]
            tvs[run] = [float(np.abs(np.diff(r[v + "_hat"][b])).sum()) / (T - S) for v in NU]
        good = [tv0["antsmc"][i] < tv0["ntsmc"][i] and tv0["antsmc"][i] < tv0["smc"][i]
                for i in range(4)]
        ok = all(good)
        rows0 = [[f"`{run}`"] + [fmt(x) for x in tv0[run]] for run in CONTROLLERS]
        rows0.append(["ANTSMC lowest"] + [mark(g) for g in good])
        goods = [tvs["antsmc"][i] < min(tvs["ntsmc"][i], tvs["smc"][i]) for i in range(4)]
        rowss = [[f"`{run}`"] + [fmt(x) for x in tvs[run]] for run in CONTROLLERS]
        rowss.append(["ANTSMC lowest"] + [mark(g) for g in goods])
        body = ("Computed from `data/<run>.csv`: the total variation Σ|ν̂_k − ν̂_(k−1)| of "
                "the logged velocity estimate (log samples, so chattering faster than the log "
                "interval is not counted).\n\n"
                f"Over [0, {fmt(w2)}] s [m/s, m/s, m/s, rad/s]:\n\n"
                + table(["run", "û", "v̂", "ŵ", "r̂"], rows0)
                + f"\n\nAfter settling (t ≥ {fmt(S)} s), per second, as `tau_total_variation` "
                  "[m/s², m/s², m/s², rad/s²] (for information; not part of the verdict):\n\n"
                + table(["run", "û", "v̂", "ŵ", "r̂"], rowss))
        self.add("c", "The adaptive observer's velocity estimate is smoother", [6, 7, 8],
                 "the ASMO (ANTSMC) gives a smoother velocity estimate than the SMO (NTSMC, SMC), "
                 "especially at the start.",
                 f"the total variation of ν̂ over [0, {fmt(SMOOTH_WINDOW)}] s is lower for "
                 "ANTSMC than for NTSMC and for SMC, on every DOF.", ok, body, embed=False)

    # (d) ---------------------------------------------------------------------------------
    def tracking(self):
        A = {d: self.m.c("antsmc", "convergence_time", d) for d in DOF}
        N = {d: self.m.c("ntsmc", "convergence_time", d) for d in DOF}
        S = {d: self.m.c("smc", "convergence_time", d) for d in DOF}

        def faster(x, s):
            return x is not None and (s is None or x < FASTER_FACTOR * s)

        def close(a, n):
            return a is not None and n is not None and abs(a - n) < FASTER_FACTOR * max(a, n)

        fa = [faster(A[d], S[d]) for d in DOF]
        fn = [faster(N[d], S[d]) for d in DOF]
        cl = [close(A[d], N[d]) for d in DOF]
        ok = all(fa) and all(fn) and all(cl)
        rows = [[f"`{run}`"] + [fmt(self.m.c(run, "convergence_time", d)) for d in DOF]
                for run in CONTROLLERS]
        half = [None if S[d] is None else FASTER_FACTOR * S[d] for d in DOF]
        diff = [None if A[d] is None or N[d] is None else abs(A[d] - N[d]) for d in DOF]
        halfmax = [None if A[d] is None or N[d] is None else FASTER_FACTOR * max(A[d], N[d])
                   for d in DOF]
        drows = [
            ["0.5 × SMC"] + [fmt(v) if v is not None else "— (SMC never converged)"
                             for v in half],
            ["ANTSMC < 0.5 × SMC"] + [mark(g) for g in fa],
            ["NTSMC < 0.5 × SMC"] + [mark(g) for g in fn],
            ["|ANTSMC − NTSMC|"] + [fmt(v) for v in diff],
            ["0.5 × max(ANTSMC, NTSMC)"] + [fmt(v) for v in halfmax],
            ["|ANTSMC − NTSMC| < 0.5 × max"] + [mark(g) for g in cl],
        ]
        rms = [[f"`{run}`"] + [fmt(self.m.c(run, "tracking_rms", d)) for d in DOF]
               for run in CONTROLLERS]
        mx = [[f"`{run}`"] + [fmt(self.m.c(run, "tracking_max", d)) for d in DOF]
              for run in CONTROLLERS]
        body = ("`convergence_time` [s] from metrics.json: the time after which "
                f"|η − η_d| stays below the band {fmt(self.m.band)} (— : never):\n\n"
                + table(["run", "x", "y", "z", "ψ"], rows)
                + "\n\nDerived:\n\n" + table(["", "x", "y", "z", "ψ"], drows)
                + f"\n\n`tracking_rms` after settling (t ≥ {fmt(self.m.settling)} s) "
                  "[m, m, m, rad], metrics.json:\n\n" + table(["run", "x", "y", "z", "ψ"], rms)
                + "\n\n`tracking_max` after settling [m, m, m, rad], metrics.json:\n\n"
                + table(["run", "x", "y", "z", "ψ"], mx))
        note = self.smc_note()
        if note:
            body += "\n\n" + note
        self.add("d", "Tracking: ANTSMC about as fast as NTSMC, both faster than SMC", [9],
                 "all three controllers are robust against the model error and the "
                 "disturbance; ANTSMC converges about as fast as NTSMC, and both converge "
                 "faster than SMC.",
                 f"on every DOF, `convergence_time` of ANTSMC and of NTSMC is < "
                 f"{fmt(FASTER_FACTOR)} × SMC's (SMC never converging counts as slower), and "
                 f"|ANTSMC − NTSMC| < {fmt(FASTER_FACTOR)} × the larger of the two.", ok, body)

    def smc_note(self):
        """When SMC's steady error reaches the band, say so: its convergence_time then measures
        when the steady error last touched the band, not a slower transient."""
        np = self.np
        band = self.m.band
        touching = [d for d in DOF if (self.m.c("smc", "tracking_max", d) or 0) >= 0.8 * band]
        if not touching:
            return ""
        above = [d for d in touching if self.m.c("smc", "tracking_max", d) > band]
        where = ", ".join(DOF_SYMBOL[d] for d in touching)
        if above and len(above) == len(touching):
            where += " (above the band on all of them)"
        elif above:
            where += f" (above the band on {', '.join(DOF_SYMBOL[d] for d in above)})"
        firsts = {}
        for run in CONTROLLERS:
            r = self.runs[run]
            row = []
            for d in DOF:
                inside = np.nonzero(np.abs(r[d] - r[d + "_d"]) < band)[0]
                row.append(float(r.t[inside[0]]) if len(inside) else None)
            firsts[run] = row
        rows = [[f"`{run}`"] + [fmt(v) for v in firsts[run]] for run in CONTROLLERS]
        return ("Note: SMC's largest error after settling (`tracking_max`) is at least 0.8 × "
                f"the band on {where}: its steady error "
                "keeps coming back to the band, so its `convergence_time` is set by the size of "
                "its steady error more than by the speed of its transient. For information, the "
                f"first time |η − η_d| < {fmt(band)} [s], computed from `data/<run>.csv`:\n\n"
                + table(["run", "x", "y", "z", "ψ"], rows))

    # (e) ---------------------------------------------------------------------------------
    def gains(self):
        np = self.np
        run = "antsmc"
        r = self.runs[run]
        S, T = self.m.settling, self.m.duration
        if T >= 2 * GAIN_WINDOW and S + GAIN_WINDOW <= T:
            w1 = (S, S + GAIN_WINDOW)
            w2 = (T - GAIN_WINDOW, T)
            rule = (f"windows: first [{fmt(w1[0])}, {fmt(w1[1])}) s after settling, last "
                    f"[{fmt(w2[0])}, {fmt(w2[1])}] s")
        else:
            mid = 0.5 * (S + T)
            w1 = (S, mid)
            w2 = (mid, T)
            rule = (f"the run is shorter than {fmt(2 * GAIN_WINDOW)} s, so the windows are the "
                    f"first half [{fmt(w1[0])}, {fmt(w1[1])}) s and the last half "
                    f"[{fmt(w2[0])}, {fmt(w2[1])}] s of the time after settling")
        m1 = (r.t >= w1[0] - 1e-12) & (r.t < w1[1] - 1e-12)
        m2 = r.t >= w2[0] - 1e-12
        rows, ok = [], True
        for key, sym, final in (("K", "K̂", "final_gain"), ("gamma2", "γ̂2", "final_gamma2")):
            for d in DOF:
                y = r[f"{key}_{d}"]
                peak = float(np.abs(y).max())
                if not (m1.any() and m2.any()):   # too few log rows after settling
                    rows.append([f"{sym} {DOF_SYMBOL[d]}", fmt(peak), "—", "— ✗", "—", "—",
                                 "— ✗", fmt(self.m.c(run, final, d))])
                    ok = False
                    continue
                ripple = float(np.ptp(y[m2]))
                a1, a2 = float(y[m1].mean()), float(y[m2].mean())
                dm = abs(a2 - a1)
                good_r = peak > 0 and ripple < GAIN_TOLERANCE * peak
                good_m = peak > 0 and dm < GAIN_TOLERANCE * peak
                ok = ok and good_r and good_m
                rows.append([f"{sym} {DOF_SYMBOL[d]}", fmt(peak), fmt(ripple),
                             pct(ripple / peak if peak > 0 else None) + " " + mark(good_r),
                             fmt(a1), fmt(a2),
                             pct(dm / peak if peak > 0 else None) + " " + mark(good_m),
                             fmt(self.m.c(run, final, d))])
        frows = []
        for c in CONTROLLERS:
            frows.append([f"`{c}`", "final_gain"]
                         + [fmt(self.m.c(c, "final_gain", d)) for d in DOF])
            frows.append([f"`{c}`", "final_gamma2"]
                         + [fmt(self.m.c(c, "final_gamma2", d)) for d in DOF])
        body = (f"Computed from `data/antsmc.csv`; {rule}; peak = max |gain| over the whole run; "
                "ripple = max − min over the last window; the last column is metrics.json's "
                "`final_gain` / `final_gamma2`.\n\n"
                + table(["gain", "peak", "ripple (last window)", "ripple / peak",
                         "mean, first window", "mean, last window", "|Δ mean| / peak",
                         "final"], rows)
                + "\n\nFinal gains of all three controllers (metrics.json; NTSMC and SMC use "
                  "fixed gains), K [m/s², rad/s² for ψ], γ2 [N, N·m for ψ]:\n\n"
                + table(["run", "metric", "x", "y", "z", "ψ"], frows))
        self.add("e", "Adaptive gains settle to constants", [10],
                 "the adaptive gains K̂ and γ̂2 of ANTSMC start at 0 and converge to constants.",
                 f"for every DOF and both gains, the ripple (max − min) over the last "
                 f"{fmt(GAIN_WINDOW)} s is < {pct(GAIN_TOLERANCE)} of the gain's peak over the "
                 f"run, and the means over the first {fmt(GAIN_WINDOW)} s after settling and the "
                 f"last {fmt(GAIN_WINDOW)} s differ by < {pct(GAIN_TOLERANCE)} of the peak (runs "
                 f"shorter than {fmt(2 * GAIN_WINDOW)} s: the last and first half after "
                 "settling).", ok, body)

    # (f) ---------------------------------------------------------------------------------
    @staticmethod
    def ratio(num, den):
        if num is None or den is None:
            return None
        if den == 0:
            return math.inf if num > 0 else None
        return num / den

    def effort(self):
        tv = {c: [self.m.c(c, "tau_total_variation", d) for d in DOF] for c in CONTROLLERS}
        rn = [self.ratio(tv["ntsmc"][i], tv["antsmc"][i]) for i in range(4)]
        rs = [self.ratio(tv["smc"][i], tv["antsmc"][i]) for i in range(4)]
        gn = [x is not None and x >= EFFORT_FACTOR for x in rn]
        gs = [x is not None and x >= EFFORT_FACTOR for x in rs]
        ok = all(gn) and all(gs)
        rows = [[f"`{c}`"] + [fmt(v) for v in tv[c]] for c in CONTROLLERS]
        drows = [["NTSMC / ANTSMC"] + [fmt(x) + " " + mark(g) for x, g in zip(rn, gn)],
                 ["SMC / ANTSMC"] + [fmt(x) + " " + mark(g) for x, g in zip(rs, gs)]]
        th = [[f"`{c}`"] + [fmt(self.m.c(c, "thrust_total_variation", u)) for u in THRUSTERS]
              for c in CONTROLLERS]
        body = (f"`tau_total_variation` after settling (t ≥ {fmt(self.m.settling)} s) "
                "[N/s, N·m/s for ψ], metrics.json:\n\n"
                + table(["run", "x", "y", "z", "ψ"], rows)
                + "\n\nDerived ratios:\n\n" + table(["", "x", "y", "z", "ψ"], drows)
                + "\n\n`thrust_total_variation` of the actual (lagged) thruster forces after "
                  "settling [N/s], metrics.json (for information; the propeller lag filters the "
                  "chattering of the commands):\n\n"
                + table(["run", "u1", "u2", "u3", "u4", "u5"], th))
        self.add("f", "Control effort: ANTSMC clearly smoother than NTSMC and SMC",
                 [11, 12, 13, 14],
                 "all three chatter at first; afterwards ANTSMC's control effort is clearly "
                 "smoother than that of NTSMC and SMC, which use fixed switching gains.",
                 f"ANTSMC's `tau_total_variation` after settling is at least "
                 f"{fmt(EFFORT_FACTOR)}× below NTSMC's and SMC's on every DOF.", ok, body)

    # (g) ---------------------------------------------------------------------------------
    def boundary_layer(self):
        rms_rows, rel_rows, ok1 = [], [], True
        for c in CONTROLLERS:
            b = c + "_bl"
            rel, good = [], []
            for d in DOF:
                x, y = self.m.c(c, "tracking_rms", d), self.m.c(b, "tracking_rms", d)
                rr = None if x is None or y is None or x == 0 else (y - x) / x
                rel.append(rr)
                good.append(rr is not None and abs(rr) < BL_RMS_TOLERANCE)
            ok1 = ok1 and all(good)
            rms_rows.append([f"`{c}`"] + [fmt(self.m.c(c, "tracking_rms", d)) for d in DOF])
            rms_rows.append([f"`{b}`"] + [fmt(self.m.c(b, "tracking_rms", d)) for d in DOF])
            rel_rows.append([f"{NAME[c]}: (BL − sgn) / sgn"]
                            + [pct(x) + " " + mark(g) for x, g in zip(rel, good)])
        tv_rows, low_rows, ok2 = [], [], True
        for c in CONTROLLERS:
            b = c + "_bl"
            good = []
            for d in DOF:
                x, y = self.m.c(c, "tau_total_variation", d), self.m.c(b, "tau_total_variation", d)
                good.append(x is not None and y is not None and y < x)
            ok2 = ok2 and all(good)
            tv_rows.append([f"`{c}`"] + [fmt(self.m.c(c, "tau_total_variation", d)) for d in DOF])
            tv_rows.append([f"`{b}`"] + [fmt(self.m.c(b, "tau_total_variation", d)) for d in DOF])
            low_rows.append([f"{NAME[c]}: BL < sgn"] + [mark(g) for g in good])
        lowest = []
        for d in DOF:
            a = self.m.c("antsmc_bl", "tau_total_variation", d)
            others = [self.m.c(b, "tau_total_variation", d) for b in ("ntsmc_bl", "smc_bl")]
            lowest.append(a is not None and all(o is not None and a < o for o in others))
        ok3 = all(lowest)
        low_rows.append(["ANTSMC_bl lowest of the BL runs"] + [mark(g) for g in lowest])
        ok = ok1 and ok2 and ok3
        delta = self.m.boundary_layer()
        dtext = (f"Δ = {fmt(delta)}" if delta is not None
                 else "Δ as given to `rovsmc paper --boundary-layer` (default 0.02; "
                      "metrics.json does not record it)")
        body = (f"Runs `*_bl` switch with sat(ŝ/Δ), {dtext}.\n\n"
                f"(g1) little change in tracking: {verdict(ok1)}. `tracking_rms` after settling "
                "[m, m, m, rad], metrics.json:\n\n"
                + table(["run", "x", "y", "z", "ψ"], rms_rows)
                + "\n\n" + table(["derived", "x", "y", "z", "ψ"], rel_rows)
                + f"\n\n(g2) chattering reduced for all three: {verdict(ok2)}; (g3) ANTSMC still "
                  f"the smoothest: {verdict(ok3)}. `tau_total_variation` after settling "
                  "[N/s, N·m/s for ψ], metrics.json:\n\n"
                + table(["run", "x", "y", "z", "ψ"], tv_rows)
                + "\n\n" + table(["derived", "x", "y", "z", "ψ"], low_rows))
        self.add("g", "Boundary layer: tracking kept, chattering reduced, ANTSMC still smoothest",
                 [15, 16, 17, 18, 19],
                 "with the boundary layer (eq. 65) tracking changes little, chattering is much "
                 "reduced for all three controllers, and ANTSMC still gives the smoothest "
                 "control effort.",
                 f"(g1) `tracking_rms` with boundary layer within {pct(BL_RMS_TOLERANCE)} of "
                 "without, for every controller and DOF; (g2) `tau_total_variation` lower with "
                 "boundary layer than without, for all three controllers on every DOF; (g3) "
                 "`antsmc_bl`'s `tau_total_variation` the lowest of the three boundary-layer "
                 "runs on every DOF.", ok, body)

    # metrics tables ----------------------------------------------------------------------
    PER_DOF = [("tracking_rms", "m, rad"), ("tracking_max", "m, rad"),
               ("convergence_time", "s"), ("observer_convergence_time", "s"),
               ("velocity_estimate_rms", "m/s, rad/s"), ("tau_total_variation", "N/s, N·m/s"),
               ("final_gain", "m/s², rad/s²"), ("final_gamma2", "N, N·m")]
    PER_THRUSTER = [("thrust_total_variation", "N/s"), ("command_total_variation", "N/s")]
    SCALARS = [("status", ""), ("simulated_time", "s"), ("control_energy", "N²·s"),
               ("saturation_fraction", "")]

    def metrics_tables(self):
        out = ["## Metrics per controller, with and without boundary layer",
               "All values from `metrics.json`, formatted with 4 significant digits (— : null, "
               "not converged or undefined); \"after settling\" means t ≥ "
               f"{fmt(self.m.settling)} s. "
               "Runs: `<controller>` switches with sgn, `<controller>_bl` with the boundary "
               "layer."]
        for c in CONTROLLERS:
            pair = (c, c + "_bl")
            out.append(f"### {NAME[c]}")
            rows = []
            for key, unit in self.PER_DOF:
                for k, run in enumerate(pair):
                    rows.append([f"`{key}` [{unit}]" if k == 0 else "", f"`{run}`"]
                                + [fmt(self.m.c(run, key, d)) for d in self.m.components(key)])
            out.append(table(["metric", "run", "x", "y", "z", "ψ"], rows))
            rows = []
            for key, unit in self.PER_THRUSTER:
                for k, run in enumerate(pair):
                    rows.append([f"`{key}` [{unit}]" if k == 0 else "", f"`{run}`"]
                                + [fmt(self.m.c(run, key, u)) for u in THRUSTERS])
            out.append(table(["metric", "run", "u1", "u2", "u3", "u4", "u5"], rows))
            rows = []
            for key, unit in self.SCALARS:
                label = f"`{key}`" + (f" [{unit}]" if unit else "")
                rows.append([label] + [fmt(self.m.c(run, key)) for run in pair])
            fault_rows = [run for run in pair if "fault" in self.m.data["controllers"][run]]
            out.append(table(["metric"] + [f"`{run}`" for run in pair], rows))
            for run in fault_rows:
                fault = json.dumps(self.m.data["controllers"][run]["fault"], sort_keys=True)
                out.append(f"`{run}` fault: `{fault}`")
        return "\n\n".join(out)

    def build(self):
        self.observer_positions()
        self.observer_velocities()
        self.smoother_estimate()
        self.tracking()
        self.gains()
        self.effort()
        self.boundary_layer()
        m = self.m
        gen = m.data.get("generator", "—")
        scen = m.data.get("scenario", "—")
        head = ["# Wang, Gu, Gao, Zhu, reproduced: the paper's claims against the simulation",
                "Written by `rovsmc_plot.py` from `metrics.json` and `data/<run>.csv` "
                f"(generator: `{gen}`). Scenario: `{scen}`. The claims are those the paper makes "
                "about its Figs. 3-19 in Section IV; each verdict is computed from the data with "
                "the numerical criterion stated.",
                table(["setting", "value"],
                      [["duration [s]", fmt(m.duration)], ["step [s]", fmt(m.step)],
                       ["log_interval [s]", fmt(m.log_interval)],
                       ["settling_time [s]", fmt(m.settling)],
                       ["convergence_band [m, rad]", fmt(m.band)],
                       ["observer_convergence_band [m, rad]", fmt(m.observer_band)]]),
                "## Summary",
                table(["claim", "figures", "criterion", "verdict"],
                      [[f"({l}) {t}", ", ".join(str(n) for n in f), crit, f"**{verdict(ok)}**"]
                       for l, t, f, crit, ok in self.claims])]
        text = "\n\n".join(head + self.sections + [self.metrics_tables()]) + "\n"
        return text


# ---------------------------------------------------------------------------------------------

def main(argv):
    parser = argparse.ArgumentParser(
        prog="rovsmc_plot.py",
        description="Draw Figs. 3-19 of Wang, Gu, Gao, Zhu and write the claims report from the "
                    "output of `rovsmc paper` (DIR/metrics.json, DIR/data/*.csv).")
    parser.add_argument("dir", metavar="DIR", help="output directory of `rovsmc paper`")
    parser.add_argument("--figures-only", action="store_true", help="do not write DIR/report.md")
    parser.add_argument("--quiet", "-q", action="store_true", help="print nothing on success")
    args = parser.parse_args(argv)

    try:
        import numpy as np
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import matplotlib.lines  # noqa: F401
    except ImportError as e:
        print(f"{PROG}: error: {e}: needs numpy and matplotlib (Debian: python3-matplotlib; "
              "run scripts/install-deps)", file=sys.stderr)
        return EXIT_INPUT

    matplotlib.rcParams.update({
        "svg.hashsalt": "rovsmc",
        "svg.fonttype": "path",
        "font.family": "DejaVu Sans",
        "font.size": 8.5,
        "axes.titlesize": 9,
        "axes.labelsize": 9,
        "axes.grid": True,
        "grid.alpha": 0.3,
        "grid.linewidth": 0.6,
        "legend.fontsize": 9,
        "figure.dpi": DPI,
        "savefig.dpi": DPI,
        "path.simplify": True,
        "agg.path.chunksize": 20000,
    })

    try:
        metrics = Metrics(os.path.join(args.dir, "metrics.json"))
        runs = {}
        for run in RUNS:
            runs[run] = Run(os.path.join(args.dir, "data", run + ".csv"), np, metrics)
        Plotter(np, plt, matplotlib, args.dir, metrics, runs, args.quiet).all()
        if not args.figures_only:
            text = Report(np, metrics, runs, args.dir).build()
            path = os.path.join(args.dir, "report.md")

            def write(p):
                with open(p, "w", encoding="utf-8", newline="\n") as f:
                    f.write(text)
            atomic_write(path, write)
            if not args.quiet:
                print(f"{PROG}: wrote {path}", flush=True)
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return EXIT_INPUT
    except OutputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return EXIT_OUTPUT
    except MemoryError:
        print(f"{PROG}: error: out of memory reading {args.dir}/data", file=sys.stderr)
        return EXIT_OUTPUT
    except Exception as e:  # a bug: one line, and the traceback on request
        if os.environ.get("ROVSMC_PLOT_DEBUG"):
            raise
        text = str(e).strip()
        last = text.splitlines()[-1] if text else ""
        print(f"{PROG}: internal error: {type(e).__name__}: {last} "
              "(set ROVSMC_PLOT_DEBUG=1 for the traceback)", file=sys.stderr)
        return EXIT_OUTPUT
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
