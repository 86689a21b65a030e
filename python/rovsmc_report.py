"""report.md of `rovsmc paper`: the paper's claims (a)-(g) judged against the simulation.

The one place where the claims are judged: every threshold below, every criterion and every
verdict. Report(np, metrics, runs).build() returns the text of report.md: a summary of the
claims, then per claim the measured numbers, the criterion and the verdict ("holds" / "does not
hold"), then the metrics.json tables of every run. verdicts() reads the verdicts back from a
report (for the tests). Every number is printed with fmt(): 4 significant digits, null as "—".

Comparison(metrics, figures).build() is report.md of `rovsmc compare`: the metrics of every
controller side by side, no claims judged.

The claims are the paper's about its POLARIS (metrics.vehicle.paper). For another vehicle the
same criteria are applied and reported as "criterion met" / "criterion not met", with this
directory's figures: the paper's claims are not judged on a vehicle the paper did not test.
"""

import json
import math
import re

from rovsmc_data import (CONTROLLERS, DOF, NAME, NU, PAPER_THRUSTER_FIGURES, RUNS, fmt,
                         thruster_figure)

# The claims' thresholds, stated once (ctest's paper_claims asserts the verdicts on the paper's
# full 50-s runs; the figures draw VELOCITY_ERROR_LIMIT).
OBSERVER_POSITION_LIMIT = 0.1   # s, claim (a)
VELOCITY_ERROR_LIMIT = 0.05     # claim (b): a quarter of the initial 0.2 error
VELOCITY_FROM = 1.0             # s, claim (b)
SMOOTH_WINDOW = 2.0             # s, claim (c)
FASTER_FACTOR = 0.5             # claim (d)
GAIN_WINDOW = 20.0              # s, claim (e)
GAIN_TOLERANCE = 0.02           # claim (e), fraction of the peak
EFFORT_FACTOR = 10.0            # claim (f)
BL_RMS_TOLERANCE = 0.30         # claim (g1)
BL_REDUCTION_FACTOR = 10.0      # claim (g2), NTSMC and SMC (fixed gains)

HOLDS, FAILS = "holds", "does not hold"          # the paper's claims, on POLARIS
MET, NOT_MET = "criterion met", "criterion not met"   # their criteria on another vehicle

DOF_SYMBOL = {"x": "x", "y": "y", "z": "z", "psi": "ψ"}
# The units of the metrics tables come from metrics.json's metric_schema. UNITS only serves the
# output of a rovsmc that did not write metric_schema (before it was added); a metric in
# neither is shown without a unit.
UNITS = {"tracking_rms": "m, rad", "tracking_max": "m, rad", "convergence_time": "s",
         "observer_convergence_time": "s", "velocity_estimate_rms": "m/s, rad/s",
         "tau_total_variation": "N/s, N·m/s", "final_gain": "m/s², rad/s²",
         "final_gamma2": "N, N·m", "thrust_total_variation": "N/s",
         "command_total_variation": "N/s", "simulated_time": "s", "control_energy": "N²·s"}
AXIS_LABEL = {"psi": "ψ"}


def unit_text(unit):
    """A metric_schema unit as the report prints it: 'N^2 s' -> 'N²·s', 'N m/s' -> 'N·m/s'."""
    return re.sub(r"(?<=[A-Za-z²]) (?=[A-Za-z])", "·", unit.replace("^2", "²"))


def pct(v):
    return "—" if v is None else fmt(100.0 * v) + " %"


def mark(ok):
    return "✓" if ok else "✗"


def verdicts(text):
    """Claim letter -> verdict, from the section headings '## (a) ...: holds' of report.md
    ('criterion met' / 'criterion not met' for a vehicle other than POLARIS)."""
    words = "|".join(re.escape(w) for w in (HOLDS, FAILS, MET, NOT_MET))
    return {m.group(1): m.group(2)
            for m in re.finditer(rf"^## \(([a-z])\) .*: ({words})$", text, re.M)}


def cell(c):
    """A table cell: a '|' inside it (|x| in a criterion) must not end the cell."""
    return str(c).replace("|", "\\|")


def table(header, rows):
    out = ["| " + " | ".join(cell(c) for c in header) + " |",
           "|" + "|".join(["---"] * len(header)) + "|"]
    for r in rows:
        out.append("| " + " | ".join(cell(c) for c in r) + " |")
    return "\n".join(out)


def fig_links(numbers):
    return "\n\n".join(f"![Fig. {n}](figures/fig{n:02d}.png)" for n in numbers)


def vehicle_figures(numbers):
    """The files of this directory's figures (base names) that show what the paper's Figs.
    `numbers` show, for a vehicle other than POLARIS: figNN, or each run's thruster figure for
    the paper's figures of POLARIS's thrusters."""
    names = []
    for n in numbers:
        for name in ([thruster_figure(r) for r in PAPER_THRUSTER_FIGURES[n]]
                     if n in PAPER_THRUSTER_FIGURES else [f"fig{n:02d}"]):
            if name not in names:
                names.append(name)
    return names


def metric_label(metrics, key):
    """`key` [unit] of a metric, its unit from metric_schema (UNITS for an older rovsmc's)."""
    unit = metrics.unit(key)
    unit = UNITS.get(key) if unit is None else unit_text(unit)
    return f"`{key}`" + (f" [{unit}]" if unit else "")


def settings_table(m):
    """The settings of the runs (metrics.json's "settings") that the metrics depend on."""
    return table(["setting", "value"],
                 [["duration [s]", fmt(m.duration)], ["step [s]", fmt(m.step)],
                  ["log_interval [s]", fmt(m.log_interval)],
                  ["settling_time [s]", fmt(m.settling)],
                  ["convergence_band [m, rad]", fmt(m.band)],
                  ["observer_convergence_band [m, rad]", fmt(m.observer_band)]])


class Report:
    def __init__(self, np, metrics, runs):
        self.np = np
        self.m = metrics
        self.runs = runs
        self.paper = metrics.vehicle.paper
        self.claims = []   # (letter, title, figures, criterion, ok)
        self.sections = []

    def verdict(self, ok):
        if self.paper:
            return HOLDS if ok else FAILS
        return MET if ok else NOT_MET

    def figures_text(self, figures):
        """The figures of a claim, as the summary and the sections name them."""
        if self.paper:
            return ", ".join(f"Fig. {n}" for n in figures)
        return ", ".join(f"`{name}`" for name in vehicle_figures(figures))

    def add(self, letter, title, figures, claim, criterion, ok, body, embed=True):
        self.claims.append((letter, title, figures, criterion, ok))
        verdict = self.verdict(ok)
        head = f"## ({letter}) {title}: {verdict}"
        figs = ", ".join(f"Fig. {n}" for n in figures)
        if self.paper:
            parts = [head, f"**Claim** ({figs}): {claim}", f"**Criterion:** {criterion}", body,
                     f"**Verdict: {verdict}.**"]
            parts.append(fig_links(figures) if embed else f"Figures: {figs}, shown above.")
        else:
            here = self.figures_text(figures)
            parts = [head, f"**The paper's claim** (its {figs}, on POLARIS): {claim}",
                     f"**Criterion:** {criterion}", body, f"**Here: {verdict}.**"]
            parts.append("\n\n".join(f"![{name}](figures/{name}.png)"
                                      for name in vehicle_figures(figures))
                         if embed else f"Figures: {here}, shown above.")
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
    def convergence(self, suffix):
        """Claim (d)'s test on the runs antsmc, ntsmc, smc + suffix: (ok, table of
        convergence_time, table of the derived numbers)."""
        A = {d: self.m.c("antsmc" + suffix, "convergence_time", d) for d in DOF}
        N = {d: self.m.c("ntsmc" + suffix, "convergence_time", d) for d in DOF}
        S = {d: self.m.c("smc" + suffix, "convergence_time", d) for d in DOF}

        def faster(x, s):
            return x is not None and (s is None or x < FASTER_FACTOR * s)

        def close(a, n):
            return a is not None and n is not None and abs(a - n) < FASTER_FACTOR * max(a, n)

        fa = [faster(A[d], S[d]) for d in DOF]
        fn = [faster(N[d], S[d]) for d in DOF]
        cl = [close(A[d], N[d]) for d in DOF]
        ok = all(fa) and all(fn) and all(cl)
        rows = [[f"`{run}{suffix}`"] + [fmt(self.m.c(run + suffix, "convergence_time", d))
                                        for d in DOF]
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
        return ok, table(["run", "x", "y", "z", "ψ"], rows), table(["", "x", "y", "z", "ψ"], drows)

    def tracking(self):
        ok, times, derived = self.convergence("")
        rms = [[f"`{run}`"] + [fmt(self.m.c(run, "tracking_rms", d)) for d in DOF]
               for run in CONTROLLERS]
        mx = [[f"`{run}`"] + [fmt(self.m.c(run, "tracking_max", d)) for d in DOF]
              for run in CONTROLLERS]
        body = ("`convergence_time` [s] from metrics.json: the time after which "
                f"|η − η_d| stays below the band {fmt(self.m.band)} (— : never):\n\n"
                + times + "\n\nDerived:\n\n" + derived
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
        rows, ok, start_rows = [], True, []
        for key, sym, final in (("K", "K̂", "final_gain"), ("gamma2", "γ̂2", "final_gamma2")):
            first = [float(r[f"{key}_{d}"][0]) for d in DOF]
            zero = [v == 0.0 for v in first]
            ok = ok and all(zero)
            start_rows.append([sym] + [fmt(v) + " " + mark(z) for v, z in zip(first, zero)])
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
                + table(["run", "metric", "x", "y", "z", "ψ"], frows)
                + "\n\nThe gains at t = 0 (the first row of `data/antsmc.csv`):\n\n"
                + table(["gain", "x", "y", "z", "ψ"], start_rows))
        self.add("e", "Adaptive gains settle to constants", [10],
                 "the adaptive gains K̂ and γ̂2 of ANTSMC start at 0 and converge to constants.",
                 "both gains are 0 at t = 0 on every DOF; "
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
        thrusters = self.m.vehicle.columns
        th = [[f"`{c}`"] + [fmt(self.m.c(c, "thrust_total_variation", u)) for u in thrusters]
              for c in CONTROLLERS]
        body = (f"`tau_total_variation` after settling (t ≥ {fmt(self.m.settling)} s) "
                "[N/s, N·m/s for ψ], metrics.json:\n\n"
                + table(["run", "x", "y", "z", "ψ"], rows)
                + "\n\nDerived ratios:\n\n" + table(["", "x", "y", "z", "ψ"], drows)
                + "\n\n`thrust_total_variation` of the actual (lagged) thruster forces after "
                  "settling [N/s], metrics.json (for information; the propeller lag filters the "
                  "chattering of the commands):\n\n"
                + table(["run"] + thrusters, th))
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
            good, ratios = [], []
            for d in DOF:
                x, y = self.m.c(c, "tau_total_variation", d), self.m.c(b, "tau_total_variation", d)
                if c == "antsmc":
                    good.append(x is not None and y is not None and y < x)
                else:
                    ratios.append(self.ratio(x, y))
                    good.append(ratios[-1] is not None and ratios[-1] >= BL_REDUCTION_FACTOR)
            ok2 = ok2 and all(good)
            tv_rows.append([f"`{c}`"] + [fmt(self.m.c(c, "tau_total_variation", d)) for d in DOF])
            tv_rows.append([f"`{b}`"] + [fmt(self.m.c(b, "tau_total_variation", d)) for d in DOF])
            if c == "antsmc":
                low_rows.append([f"{NAME[c]}: BL < sgn"] + [mark(g) for g in good])
            else:
                low_rows.append([f"{NAME[c]}: sgn / BL ≥ {fmt(BL_REDUCTION_FACTOR)}"]
                                + [fmt(x) + " " + mark(g) for x, g in zip(ratios, good)])
        lowest = []
        for d in DOF:
            a = self.m.c("antsmc_bl", "tau_total_variation", d)
            others = [self.m.c(b, "tau_total_variation", d) for b in ("ntsmc_bl", "smc_bl")]
            lowest.append(a is not None and all(o is not None and a < o for o in others))
        ok3 = all(lowest)
        low_rows.append(["ANTSMC_bl lowest of the BL runs"] + [mark(g) for g in lowest])
        order, times, derived = self.convergence("_bl")
        ok1 = ok1 and order
        ok = ok1 and ok2 and ok3
        delta = self.m.boundary_layer()
        dtext = (f"Δ = {fmt(delta)}" if delta is not None
                 else "Δ as given to `rovsmc paper --boundary-layer` (default 0.02; "
                      "metrics.json does not record it)")
        body = (f"Runs `*_bl` switch with sat(ŝ/Δ), {dtext}.\n\n"
                f"(g1) little change in tracking: {self.verdict(ok1)}. `tracking_rms` after "
                "settling [m, m, m, rad], metrics.json:\n\n"
                + table(["run", "x", "y", "z", "ψ"], rms_rows)
                + "\n\n" + table(["derived", "x", "y", "z", "ψ"], rel_rows)
                + "\n\nThe convergence order of (d) with the boundary layer (Fig. 15), "
                  "`convergence_time` [s], metrics.json:\n\n" + times + "\n\n" + derived
                + f"\n\n(g2) chattering reduced for all three: {self.verdict(ok2)}; (g3) ANTSMC "
                  f"still the smoothest: {self.verdict(ok3)}. `tau_total_variation` after settling "
                  "[N/s, N·m/s for ψ], metrics.json:\n\n"
                + table(["run", "x", "y", "z", "ψ"], tv_rows)
                + "\n\n" + table(["derived", "x", "y", "z", "ψ"], low_rows))
        self.add("g", "Boundary layer: tracking kept, chattering reduced, ANTSMC still smoothest",
                 [15, 16, 17, 18, 19],
                 "with the boundary layer (eq. 65) tracking changes little, chattering is much "
                 "reduced for all three controllers, and ANTSMC still gives the smoothest "
                 "control effort.",
                 f"(g1) `tracking_rms` with boundary layer within {pct(BL_RMS_TOLERANCE)} of "
                 "without, for every controller and DOF, and (d)'s criterion on "
                 "`convergence_time` holds for the boundary-layer runs; (g2) "
                 "`tau_total_variation` with boundary layer at least "
                 f"{fmt(BL_REDUCTION_FACTOR)}× lower than without for NTSMC and SMC, and lower "
                 "for ANTSMC (whose adaptive K̂ already keeps its switching small), on every "
                 "DOF; (g3) "
                 "`antsmc_bl`'s `tau_total_variation` the lowest of the three boundary-layer "
                 "runs on every DOF.", ok, body)

    # metrics tables ----------------------------------------------------------------------
    def metric_groups(self, pair):
        """The metrics of a pair of runs by name, in metrics.json's order: per-axis metrics
        grouped by their axes ((x, y, z, psi), (u1, ..., u5), ...), then the scalars."""
        groups, scalars = {}, []
        for run in pair:
            axes, names = self.m.metric_names(run)
            for key in axes:
                subs = tuple(self.m.c(run, key))
                if key not in groups.setdefault(subs, []):
                    groups[subs].append(key)
            scalars += [k for k in names if k not in scalars]
        return groups, scalars

    def label(self, key):
        return metric_label(self.m, key)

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
            groups, scalars = self.metric_groups(pair)
            for subs, keys in groups.items():
                rows = []
                for key in keys:
                    for k, run in enumerate(pair):
                        rows.append([self.label(key) if k == 0 else "", f"`{run}`"]
                                    + [fmt(self.m.c(run, key, a)) for a in subs])
                out.append(table(["metric", "run"] + [AXIS_LABEL.get(a, a) for a in subs], rows))
            rows = [[self.label(key)] + [fmt(self.m.c(run, key)) for run in pair]
                    for key in scalars]
            out.append(table(["metric"] + [f"`{run}`" for run in pair], rows))
            for run in pair:
                if "fault" in self.m.data["controllers"][run]:
                    fault = json.dumps(self.m.data["controllers"][run]["fault"], sort_keys=True)
                    out.append(f"`{run}` fault: `{fault}`")
        return "\n\n".join(out)

    def title(self, gen, scen):
        """The heading and the first paragraph of report.md."""
        written = ("Written by `rovsmc_plot.py` from `metrics.json` and `data/<run>.csv` "
                   f"(generator: `{gen}`). Scenario: `{scen}`.")
        if self.paper:
            return ["# Wang, Gu, Gao, Zhu, reproduced: the paper's claims against the simulation",
                    written + " The claims are those the paper makes about its Figs. 3-19 in "
                    "Section IV; each verdict is computed from the data with the numerical "
                    "criterion stated."]
        v = self.m.vehicle
        vehicle = f"The vehicle `{v.name}`" if v.name else "This scenario's vehicle"
        return ["# The criteria of Wang, Gu, Gao, Zhu's claims on another vehicle",
                written + f" {vehicle} has {v.count} thruster"
                + ("" if v.count == 1 else "s") + f" ({', '.join(v.columns)}); the paper's "
                "claims (a)-(g) are about its POLARIS (five thrusters) and its Figs. 3-19, so "
                "they are not judged here. Each section states the paper's claim, applies its "
                "numerical criterion to these runs and says whether the criterion is met on "
                "this vehicle. The figures `fig03`-`fig10` and `fig15` show what the paper's "
                "Figs. 3-10 and 15 show; the thruster forces of each run are in "
                f"`{thruster_figure('<run>')}`."]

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
        head = self.title(gen, scen) + [
                settings_table(m),
                "## Summary",
                table(["claim", "figures" if self.paper else "figures here", "criterion",
                       "verdict" if self.paper else "on this vehicle"],
                      [[f"({l}) {t}", ", ".join(str(n) for n in f) if self.paper
                        else self.figures_text(f), crit, f"**{self.verdict(ok)}**"]
                       for l, t, f, crit, ok in self.claims])]
        text = "\n\n".join(head + self.sections + [self.metrics_tables()]) + "\n"
        return text


class Comparison:
    """report.md of `rovsmc compare`: one table with a row per controller of metrics.json (in
    its order, whatever its status) and a column per metric of COMPARED, each cell the metric's
    values per DOF from metrics.json; then the figures. Comparison(metrics, figures).build(),
    `figures` the base names of the files in DIR/figures."""

    # The metrics compared, in the table's order: tracking, convergence, estimation, effort.
    COMPARED = ["tracking_rms", "tracking_max", "convergence_time", "velocity_estimate_rms",
                "observer_convergence_time", "tau_total_variation"]

    def __init__(self, metrics, figures):
        self.m = metrics
        self.figures = figures

    def values(self, name, key):
        """The metric's values of controller `name` joined by " / ", "—" if it has none (a run
        that did not complete has no metrics)."""
        c = self.m.data["controllers"][name]
        v = c.get(key) if isinstance(c, dict) else None
        if isinstance(v, dict):
            return " / ".join(fmt(x) for x in v.values())
        return fmt(v)

    def components(self, key):
        """The components of a per-DOF metric as the header names them: x / y / z / ψ."""
        e = (self.m.schema or {}).get(key)
        subs = e["components"] if e else (NU if key == "velocity_estimate_rms" else DOF)
        return " / ".join(AXIS_LABEL.get(a, a) for a in subs)

    def status(self, name):
        c = self.m.data["controllers"][name]
        status = c.get("status", "—") if isinstance(c, dict) else "—"
        return status if status == "ok" else f"**{status}**"

    def build(self):
        m = self.m
        names = list(m.data["controllers"])
        header = ["controller", "status"] + [f"{metric_label(m, k)} {self.components(k)}"
                                              for k in self.COMPARED]
        rows = [[f"`{n}`", self.status(n)] + [self.values(n, k) for k in self.COMPARED]
                for n in names]
        described = []
        for k in self.COMPARED:
            e = (m.schema or {}).get(k)
            if e and e.get("description"):
                described.append(f"- {metric_label(m, k)}: {e['description']}")
        listed = ", ".join(f"`{n}`" for n in names)
        out = [f"# Comparison of {listed}",
               "Written by `rovsmc_plot.py --compare` from `metrics.json` and `<controller>.csv` "
               f"(generator: `{m.data.get('generator', '—')}`). Scenario: "
               f"`{m.data.get('scenario', '—')}`.",
               settings_table(m),
               "## Metrics",
               "All values from `metrics.json`, 4 significant digits, per DOF in the order of the "
               "column's heading (— : null, e.g. never within the band, or no value); \"after "
               f"settling\" means t ≥ {fmt(m.settling)} s. The other metrics of each run "
               "(thrust variation, control energy, saturation, final gains) are in "
               "`metrics.json`.",
               table(header, rows),
               "\n".join(described),
               "## Figures",
               "Every controller's curves overlaid, in the colours and styles of the legends."]
        for f in self.figures:
            out.append(f"![{f}](figures/{f}.png)")
        return "\n\n".join(part for part in out if part) + "\n"
