"""Figs. 3-19 of Wang, Gu, Gao, Zhu from the output of `rovsmc paper` (see rovsmc_plot.py).

Plotter(np, plt, mpl, DIR, metrics, runs, quiet).all() writes DIR/figures/NAME.png and .svg,
each atomically; the same input gives byte-identical files, whether the figures are drawn in
parallel (forked workers, ROVSMC_PLOT_JOBS) or not. For the paper's POLARIS the figures are
fig03..fig19. Figs. 11-14 and 16-19 show its thrusters u1-u4 and u5; for a vehicle with another
number N of thrusters (metrics.vehicle) they are replaced by thrusters_<run>: the N thruster
forces of one run, with their limits when known. setup(matplotlib) sets the one style of every
figure. numpy and matplotlib are passed in by the caller.
"""

import math
import os

from rovsmc_data import (BL_RUNS, COMPARE_FIGURES, CONTROLLERS, DOF, NAME, NU, InputError,
                         atomic_write, fmt, make_dir, remove, thruster_figure)
from rovsmc_report import VELOCITY_ERROR_LIMIT

PROG = "rovsmc_plot"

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
# The controllers of a `rovsmc run` output may have any names: those not the paper's take the
# other Okabe-Ito colours in the order of metrics.json, and the solid overlay style.
OTHER_COLORS = ["#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000"]
LIMIT = dict(color="0.35", linestyle=(0, (5, 3)), linewidth=0.9)   # a thruster's force limits

DOF_TEX = {"x": "x", "y": "y", "z": "z", "psi": r"\psi"}
DOF_UNIT = {"x": "m", "y": "m", "z": "m", "psi": "rad"}
NU_UNIT = {"u": "m/s", "v": "m/s", "w": "m/s", "r": "rad/s"}

DPI = 150
ZOOM_LENGTH = 0.5               # s, chattering windows
ZOOM_START = 30.0               # s, preferred start of the chattering windows (u1-u4)
U5_ZOOM_LENGTH = 2.0            # s, the u5 window (placed where the sgn runs chatter most)


def setup(matplotlib):
    """The style of every figure; fixed hash salt and no dates, so the SVGs are reproducible."""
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


def base(run):
    """The controller a run is of: "ntsmc" for "ntsmc_bl"."""
    return run[:-3] if run.endswith("_bl") else run


class Plotter:
    def __init__(self, np, plt, mpl, dirpath, metrics, runs, quiet, layout="paper"):
        """layout "paper": the six runs of `rovsmc paper`, Figs. 3-19; "run": the runs of
        `rovsmc run` (any controllers, any names), four figures per run (run_tasks());
        "compare": the runs of `rovsmc compare` overlaid (compare_tasks())."""
        self.np, self.plt, self.mpl = np, plt, mpl
        self.layout = layout
        others = [self.base(r) for r in runs if self.base(r) not in COLOR]
        self.color = dict(COLOR, **{c: OTHER_COLORS[i % len(OTHER_COLORS)]
                                    for i, c in enumerate(dict.fromkeys(others))})
        self.figdir = os.path.join(dirpath, "figures")
        self.m = metrics
        self.runs = runs
        self.quiet = quiet
        self.vehicle = metrics.vehicle
        T = metrics.duration
        length = min(ZOOM_LENGTH, 0.2 * T)
        start = ZOOM_START if T >= ZOOM_START + length else max(0.0, 0.6 * T)
        self.zoom = (start, min(start + length, T))
        if self.vehicle.paper and layout == "paper":
            self.zoom5 = self.strongest_window([runs[n] for n in CONTROLLERS],
                                               self.vehicle.columns[4], U5_ZOOM_LENGTH)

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
        """A figure titled "Fig. number — title" (a paper figure) or, number None, "title"."""
        fig = self.plt.figure(figsize=(width, height), dpi=DPI, layout="constrained")
        band = 0.42 + (0.32 if legend_handles else 0.0)
        fig.get_layout_engine().set(rect=(0, 0, 1, 1 - band / height), h_pad=0.04, w_pad=0.04)
        heading = title if number is None or isinstance(number, str) else \
            f"Fig. {number} — {title}"
        fig.text(0.5, 1 - 0.08 / height, heading, ha="center", va="top",
                 fontsize=12.5, fontweight="bold")
        if legend_handles:
            fig.legend(handles=legend_handles, loc="upper center", ncol=ncol or len(legend_handles),
                       bbox_to_anchor=(0.5, 1 - 0.40 / height), frameon=False, fontsize=9.5,
                       handlelength=3.0)
        return fig

    def base(self, run):
        """The controller a run is of (base(run)); in a comparison every run is its own."""
        return run if self.layout == "compare" else base(run)

    def name(self, run):
        """The controller's name in a legend: the paper's for its three, else the run's; in a
        comparison the name it has in metrics.json and report.md."""
        return run if self.layout == "compare" else NAME.get(base(run), base(run))

    def overlay(self, run):
        """The overlay style of a run's curves; in a comparison the styles of the paper's three
        in the order of the runs, so that any names stay distinguishable."""
        if self.layout == "compare":
            styles = list(OVERLAY.values())
            return styles[list(self.runs).index(run) % len(styles)]
        return OVERLAY.get(self.base(run), OVERLAY["antsmc"])

    def solid(self, run):
        """overlay(run) with a thin solid line for a dashed one: dashes break up a signal that
        chatters (a sliding-mode observer's estimate error)."""
        style = dict(self.overlay(run))
        if style["linestyle"] != "-":
            style.update(linestyle="-", linewidth=0.8)
        return style

    def marker_level(self, run):
        """The height of a run's convergence marker, a fraction of the error axis: one level
        per controller, so that markers at the same time do not hide each other."""
        if self.layout == "compare":
            return 0.9 - 0.14 * (list(self.runs).index(run) % 5)
        return {"antsmc": 0.9, "ntsmc": 0.76, "smc": 0.62}.get(self.base(run), 0.9)

    def line(self, label, **style):
        return self.mpl.lines.Line2D([], [], label=label, **style)

    def save(self, fig, number):
        """Writes figNN.png/.svg, NN = number, or NAME.png/.svg for a name."""
        base = os.path.join(self.figdir, number if isinstance(number, str) else f"fig{number:02d}")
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
        handles = [self.line(f"real η ({self.name(name)})", color=self.color[base(name)], **REAL),
                   self.line("estimated η̂ (observer)", **EST),
                   self.line(f"inset: observer_convergence_time (|η − η̂| < "
                             f"{fmt(self.m.observer_band)} from then on)", color="0.45",
                             linewidth=0.8)]
        fig = self.figure(number, f"Real and estimated position, output feedback {self.name(name)}",
                          12, 7.6, handles)
        axes = fig.subplots(2, 2)
        for ax, d in zip(axes.flat, DOF):
            y, yh = run[d], run[d + "_hat"]
            for sig, style in ((y, dict(color=self.color[base(name)], **REAL)), (yh, EST)):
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
            ins.plot(run.t[w], y[w], color=self.color[base(name)], **REAL)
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
        handles = [self.line(f"real ν ({self.name(name)})", color=self.color[base(name)], **REAL),
                   self.line("estimated ν̂ (observer)", **EST),
                   self.line(f"±{fmt(VELOCITY_ERROR_LIMIT)} around ν (claim b)", color="0.6",
                             linewidth=0.8, linestyle="-")]
        fig = self.figure(number, f"Real and estimated velocity, output feedback {self.name(name)}",
                          12, 9.6, handles)
        axes = fig.subplots(4, 2, gridspec_kw=dict(width_ratios=[1.6, 1]))
        for row, v in enumerate(NU):
            y, yh = run[v], run[v + "_hat"]
            ax, az = axes[row]
            for sig, style in ((y, dict(color=self.color[base(name)], **REAL)), (yh, EST)):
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
            az.plot(run.t[w], y[w], color=self.color[base(name)], **REAL)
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
        handles += [self.line(self.name(n), color=self.color[self.base(n)],
                              **self.overlay(n)) for n in names]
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
                c = self.base(n)
                tt, yy = self.decimate(r.t, r[d])
                ax.plot(tt, yy, color=self.color[c], **self.overlay(c))
                tt, ee = self.decimate(r.t, r[d] - r[d + "_d"])
                ae.plot(tt, ee, color=self.color[c], **self.overlay(c))
                tc = self.m.c(n, "convergence_time", d)
                if tc is not None:
                    ae.plot([tc], [self.marker_level(n) * elim], marker="v", color=self.color[c],
                            markersize=7, markeredgecolor="white", markeredgewidth=0.5, zorder=6,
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
        handles = [self.line(f"$\\hat K$ ({self.name(name)})", color=self.color[base(name)], **REAL),
                   self.line(f"$\\hat\\gamma_2$ ({self.name(name)})", color="#CC79A7", **REAL)]
        fig = self.figure(number, f"Estimated parameters of {self.name(name)}: "
                          "adaptive gains $\\hat K$ and $\\hat\\gamma_2$", 12, 9.6, handles)
        axes = fig.subplots(4, 2)
        kunit = {"x": "m/s²", "y": "m/s²", "z": "m/s²", "psi": "rad/s²"}
        gunit = {"x": "N", "y": "N", "z": "N", "psi": "N·m"}
        for row, d in enumerate(DOF):
            ak, ag = axes[row]
            for ax, key, color, unit, sub in (
                    (ak, "K_" + d, self.color[base(name)], kunit[d], f"\\hat K_{{{DOF_TEX[d]}}}"),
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

    def zoom_panel(self, az, run, ch, color, span, title, xlabel, window, unit="N"):
        np = self.np
        t0, t1 = window
        w = self.window(run, t0, t1)
        y = run[ch][w]
        az.plot(run.t[w], y, color=color, linewidth=1.0)
        mid = 0.5 * (float(y.max()) + float(y.min()))
        az.set_ylim(mid - 0.5 * span, mid + 0.5 * span)
        az.set_xlim(t0, t1)
        az.yaxis.get_major_formatter().set_useOffset(False)
        az.text(0.02, 0.04, f"peak-to-peak {fmt(np.ptp(y))} {unit}", transform=az.transAxes,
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
        horizontal = self.vehicle.columns[:4]   # POLARIS's u1-u4
        spans = self.zoom_spans(set_names, horizontal, self.zoom)
        handles = [self.line(f"{NAME[c]}: actual (lagged) thruster force", color=COLOR[c], **REAL)]
        fig = self.figure(number, title, 12, 9.6, handles)
        axes = fig.subplots(4, 2, gridspec_kw=dict(width_ratios=[1.6, 1]))
        for row, ch in enumerate(horizontal):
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
        vertical = self.vehicle.columns[4]   # POLARIS's u5
        span = self.zoom_spans(names, [vertical], self.zoom5)[vertical]
        handles = [self.line(NAME[n.replace("_bl", "")], color=COLOR[n.replace("_bl", "")], **REAL)
                   for n in names]
        fig = self.figure(number, title, 12, 7.6, handles)
        gs = fig.add_gridspec(2, 3, height_ratios=[1.25, 1])
        ax = fig.add_subplot(gs[0, :])
        # Draw the fixed-gain controllers first so that ANTSMC stays visible on top.
        for n in reversed(names):
            r = self.runs[n]
            tt, yy = self.decimate(r.t, r[vertical], 2500)
            ax.plot(tt, yy, color=COLOR[n.replace("_bl", "")], linewidth=0.9)
        ax.axvspan(t0, t1, color="0.8", zorder=0, linewidth=0)
        self.finish_time_axis(ax, 0, T)
        ax.set_ylabel("$u_5$ [N]")
        ax.set_title("$u_5$ (vertical thruster), whole run; grey band: zoomed below, the "
                     f"{fmt(t1 - t0)} s after settling where the sgn runs' $u_5$ varies most")
        for i, n in enumerate(names):
            az = fig.add_subplot(gs[1, i])
            c = n.replace("_bl", "")
            self.zoom_panel(az, self.runs[n], vertical, COLOR[c], span,
                            f"{NAME[c]}: zoom t = {t0:g}–{t1:g} s (span {fmt(span)} N)", True,
                            self.zoom5)
            if i == 0:
                az.set_ylabel("$u_5$ [N]")
        return self.save(fig, number)

    # -- any other vehicle: the N thruster forces of one run ---------------------------------

    def scale_to_signal(self, ax, y, limits):
        """The vertical scale of a thruster's force: the signal's own range (padded), not the
        limits when the signal stays far inside them; each limit within that view is drawn as a
        dashed line, the others are named in a note."""
        lo, hi = float(y.min()), float(y.max())
        pad = 0.08 * max(hi - lo, 1e-6 * max(abs(lo), abs(hi), 1.0))
        lo, hi = lo - pad, hi + pad
        if limits:
            # A limit just outside the signal's range is drawn (the view grows to it) when it
            # costs at most a third more height: the signal touching its limit is the point.
            for limit in limits:
                if limit < lo and lo - limit <= (hi - lo) / 3:
                    lo = limit - 0.5 * pad
                elif limit > hi and limit - hi <= (hi - lo) / 3:
                    hi = limit + 0.5 * pad
            off = []
            for limit in limits:
                if lo <= limit <= hi:
                    ax.axhline(limit, **LIMIT)
                else:
                    off.append(fmt(limit))
            if off:
                ax.text(0.99, 0.96, f"limits {' / '.join(off)} N off scale", ha="right",
                        va="top", transform=ax.transAxes, fontsize=7, color="0.3",
                        bbox=dict(boxstyle="round,pad=0.2", facecolor="white", edgecolor="0.8",
                                  alpha=0.85))
        ax.set_ylim(lo, hi)

    # -- `rovsmc run`: the body force tau of one run ----------------------------------------

    def body_force(self, figure, name, title):
        """tau_x..tau_psi, the controller's output before allocation, of run `name`: the whole
        run and a zoom on the chattering window of the thruster figures."""
        run = self.runs[name]
        c = self.base(name)
        T = self.m.duration
        window = self.zoom
        channels = ["tau_" + d for d in DOF]
        unit = {"x": "N", "y": "N", "z": "N", "psi": "N·m"}
        spans = self.zoom_spans([name], channels, window)
        handles = [self.line(f"{self.name(name)}: body force τ (before allocation)",
                             color=self.color[c], **REAL)]
        fig = self.figure(figure, title, 12, 9.6, handles)
        axes = fig.subplots(4, 2, gridspec_kw=dict(width_ratios=[1.6, 1]))
        for row, (d, ch) in enumerate(zip(DOF, channels)):
            ax, az = axes[row]
            tt, yy = self.decimate(run.t, run[ch])
            ax.plot(tt, yy, color=self.color[c], linewidth=0.9)
            ax.axvspan(window[0], window[1], color="0.8", zorder=0, linewidth=0)
            self.finish_time_axis(ax, 0, T, xlabel=(row == 3))
            ax.set_ylabel(f"$\\tau_{{{DOF_TEX[d]}}}$ [{unit[d]}]")
            ax.set_title(f"$\\tau_{{{DOF_TEX[d]}}}$, whole run (grey: zoomed at right)")
            self.zoom_panel(az, run, ch, self.color[c], spans[ch],
                            f"zoom t = {window[0]:g}–{window[1]:g} s", row == 3, window, unit[d])
        return self.save(fig, figure)

    def all_thrusters(self, figure, name, set_names, title):
        """Figure file `figure`: every thruster of run `name`, two per row: the whole run (with
        the thruster's limits dashed, when known) and a zoom on the chattering window of Figs.
        11-13, its span shared by the runs of `set_names`."""
        run = self.runs[name]
        c = self.base(name)
        T = self.m.duration
        t0, t1 = self.zoom
        v = self.vehicle
        spans = self.zoom_spans(set_names, v.columns, self.zoom)
        handles = [self.line(f"{self.name(c)}: actual (lagged) thruster force", color=self.color[c], **REAL)]
        if v.limits:
            handles.append(self.line("thrust limits (max_backward, max_forward)", **LIMIT))
        pairs = 1 if v.count == 1 else 2
        rows = -(-v.count // pairs)
        fig = self.figure(None, title, 12 if pairs == 1 else 16, 0.74 + 2.2 * rows, handles)
        ratios = [1.6, 1] if pairs == 1 else [1.6, 1, 0.08, 1.6, 1]
        gs = fig.add_gridspec(rows, len(ratios), width_ratios=ratios)
        for k, ch in enumerate(v.columns):
            row, col = k // pairs, 3 * (k % pairs)
            last = k + pairs >= v.count   # no thruster drawn below this one
            ax, az = fig.add_subplot(gs[row, col]), fig.add_subplot(gs[row, col + 1])
            tt, yy = self.decimate(run.t, run[ch])
            ax.plot(tt, yy, color=self.color[c], linewidth=0.9)
            self.scale_to_signal(ax, run[ch], v.limits[k] if v.limits else None)
            ax.axvspan(t0, t1, color="0.8", zorder=0, linewidth=0)
            self.finish_time_axis(ax, 0, T, xlabel=last)
            symbol = f"$u_{{{k + 1}}}$"
            named = "" if v.labels[k] == ch else f" ({v.labels[k]})"
            ax.set_ylabel(f"{symbol} [N]")
            ax.set_title(f"{symbol}{named}, whole run (grey: zoomed at right)")
            self.zoom_panel(az, run, ch, self.color[c], spans[ch],
                            f"zoom t = {t0:g}–{t1:g} s (span {fmt(spans[ch])} N)", last,
                            self.zoom)
        return self.save(fig, figure)

    # -- `rovsmc compare`: the estimate errors of every controller ---------------------------

    def estimate_errors(self, figure, names, title):
        """eta - eta_hat (left) and nu - nu_hat (right) per DOF of the runs `names`, overlaid;
        each panel clipped to 2.5 x the largest error after settling (the first instants of
        the observers' convergence are larger), ▼ at each run's observer_convergence_time."""
        np = self.np
        T = self.m.duration
        S = self.m.settling
        band = self.m.observer_band
        handles = [self.line(self.name(n), color=self.color[self.base(n)], **self.solid(n))
                   for n in names]
        handles.append(self.line(f"observer convergence band ±{fmt(band)}", color="0.5",
                                 linewidth=0.8, linestyle=(0, (5, 3))))
        fig = self.figure(figure, title, 12, 10.0, handles)
        axes = fig.subplots(4, 2)
        for row, (d, v) in enumerate(zip(DOF, NU)):
            for ax, key, unit, position in ((axes[row][0], d, DOF_UNIT[d], True),
                                            (axes[row][1], v, NU_UNIT[v], False)):
                late = 0.0
                for n in names:
                    r = self.runs[n]
                    e = r[key] - r[key + "_hat"]
                    late = max(late, float(np.abs(e[r.t >= S]).max()))
                    tt, ee = self.decimate(r.t, e)
                    ax.plot(tt, ee, color=self.color[self.base(n)], **self.solid(n))
                lim = max(2.5 * late, 2.0 * band if position else 0.0)
                if not lim > 0:   # exact estimates (the ideal estimator): any scale shows it
                    lim = 2.0 * band
                if position:
                    for n in names:
                        tc = self.m.c(n, "observer_convergence_time", d)
                        if tc is not None:
                            ax.plot([tc], [self.marker_level(n) * lim], marker="v",
                                    color=self.color[self.base(n)], markersize=7,
                                    markeredgecolor="white", markeredgewidth=0.5, zorder=6,
                                    linestyle="none")
                    for b in (-band, band):
                        ax.axhline(b, color="0.5", linewidth=0.8, linestyle=(0, (5, 3)))
                ax.axhline(0, color="0.75", linewidth=0.6)
                ax.set_ylim(-lim, lim)
                self.finish_time_axis(ax, 0, T, xlabel=(row == 3))
                sym = DOF_TEX[key] if position else key
                ax.set_ylabel(f"${sym} - \\hat{{{sym}}}$ [{unit}]")
                what = "position" if position else "velocity"
                ax.set_title(f"{what} estimate error ${sym} - \\hat{{{sym}}}$ (clipped"
                             + ("; ▼ observer_convergence_time)" if position else ")"))
        return self.save(fig, figure)

    # -- all --------------------------------------------------------------------------------

    def remove_temporaries(self):
        import glob
        for name in self.names():
            for ext in ("png", "svg"):
                for tmp in glob.glob(os.path.join(glob.escape(self.figdir),
                                                  f".{name}.{ext}.*.tmp")):
                    remove(tmp)

    def names(self):
        """The base names of the figure files, in the order of tasks()."""
        return [n if isinstance(n, str) else f"fig{n:02d}"
                for n in (args[0] for _, args in self.tasks())]

    def tasks(self):
        """The figures as (method, arguments), in order: for POLARIS, Figs. 3-19."""
        if self.layout == "run":
            return self.run_tasks()
        if self.layout == "compare":
            return self.compare_tasks()
        return self.paper_tasks() if self.vehicle.paper else self.vehicle_tasks()

    def run_tasks(self):
        """A `rovsmc run` output, per run in metrics.json's order: tracking_RUN (eta against
        eta_d and the error), positions_RUN and velocities_RUN (the observer's estimates),
        tau_RUN (the body force) and thrusters_RUN (every thruster, scaled to its signal)."""
        t = []
        names = list(self.runs)
        for run in names:
            n = self.name(run)
            t.append(("tracking", (f"tracking_{run}", [run], f"Tracking of {n}")))
            t.append(("positions", (f"positions_{run}", run)))
            t.append(("velocities", (f"velocities_{run}", run)))
            t.append(("body_force", (f"tau_{run}", run, f"Body force τ of {n}")))
            t.append(("all_thrusters", (thruster_figure(run), run, names,
                                        f"Thruster forces of {n}")))
            if "current_x" in self.runs[run].col:  # a run in an ocean current (docs/model.md)
                t.append(("current", (f"current_{run}", run, f"Ocean current of {n}")))
        return t

    def current(self, figure, name, title):
        """The run's ocean current V_c (earth-fixed, NED; the CSV's current_x..z): its three
        components, and its horizontal speed and the direction it flows to."""
        np = self.np
        run = self.runs[name]
        T = self.m.duration
        cx, cy, cz = run["current_x"], run["current_y"], run["current_z"]
        fig = self.figure(figure, title, 12, 6.4)
        axes = fig.subplots(2, 1)
        for label, y, color in (("north $V_{c,x}$", cx, "C0"), ("east $V_{c,y}$", cy, "C1"),
                                ("down $V_{c,z}$", cz, "C2")):
            tt, yy = self.decimate(run.t, y)
            axes[0].plot(tt, yy, color=color, linewidth=0.9, label=label)
        axes[0].set_ylabel("$V_c$ [m/s]")
        axes[0].set_title("earth-fixed current (NED)")
        axes[0].legend(loc="best", fontsize=8)
        self.finish_time_axis(axes[0], 0, T, xlabel=False)
        tt, speed = self.decimate(run.t, np.hypot(cx, cy))
        axes[1].plot(tt, speed, color="C0", linewidth=0.9)
        axes[1].set_ylabel("horizontal speed [m/s]", color="C0")
        axes[1].set_title("horizontal speed and the direction it flows to (from north to east)")
        twin = axes[1].twinx()
        tt, direction = self.decimate(run.t, np.degrees(np.arctan2(cy, cx)))
        twin.plot(tt, direction, color="C3", linewidth=0.9)
        twin.set_ylabel("direction [deg]", color="C3")
        self.finish_time_axis(axes[1], 0, T, xlabel=True)
        return self.save(fig, figure)

    def compare_tasks(self):
        """A `rovsmc compare` output, its runs overlaid in metrics.json's order (COMPARE_FIGURES):
        tracking (eta against eta_d and the error), estimate_errors (eta - eta_hat, nu - nu_hat),
        then thrusters_RUN per run (every thruster, the zooms on one scale for all runs)."""
        names = list(self.runs)
        listed = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]
        t = [("tracking", (COMPARE_FIGURES[0], names, f"Tracking of {listed}")),
             ("estimate_errors", (COMPARE_FIGURES[1], names, f"Estimate errors of {listed}"))]
        for run in names:
            t.append(("all_thrusters", (thruster_figure(run), run, names,
                                        f"Thruster forces of {run}")))
        return t

    def vehicle_tasks(self):
        """Another vehicle: the paper's Figs. 3-10 and 15 (positions, velocities, tracking,
        gains: the same for any vehicle), then the thrusters of each of the six runs."""
        t = [task for task in self.paper_tasks() if task[0] not in ("thrusters",
                                                                   "vertical_thruster")]
        columns = self.vehicle.columns
        which = (f"force {columns[0]}" if len(columns) == 1
                 else f"forces {columns[0]}–{columns[-1]}")
        for names, suffix in ((CONTROLLERS, ""), (BL_RUNS, " with boundary layer")):
            for run in names:
                title = (f"Thruster {which} of output feedback "
                         f"{NAME[run.replace('_bl', '')]}{suffix}")
                t.append(("all_thrusters", (thruster_figure(run), run, names, title)))
        return t

    def paper_tasks(self):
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
