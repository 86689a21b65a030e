#!/usr/bin/env python3
"""Figures of a `rovsmc study` output directory (runs.csv, summary.json).

    rovsmc_study_plot.py DIR [--quiet]

writes DIR/figures/study_boxplots.png: per controller, box plots (5th-95th percentile whiskers)
of the main metrics over the ok runs; and, for a sweep, DIR/figures/study_sweep.png: the median
max-DOF tracking RMS over the grid (a heat map per controller for two keys, a curve per
controller for one). runs.csv is read by its header's column names (rovsmc_data.load_study,
the loader rovsmc_plot.py uses too); each figure is written atomically. Any thruster count
and a sweep over vehicles work alike: the figures use the per-DOF and scalar metrics, and a
sweep key whose values are not all numbers (vehicle: [polaris, bluerov2_heavy]) is drawn as
categories. Needs numpy and matplotlib (Debian: python3-matplotlib).

Failures are one line on stderr, `rovsmc_study_plot.py: error: WHAT: DETAIL`, WHAT saying
which kind (`rovsmc study` repeats the line in its warning): `missing Python module` (numpy,
matplotlib or rovsmc_data.py not importable by this interpreter), `bad input` (a missing or
malformed runs.csv or summary.json: the file and line), `column mismatch` (a runs.csv row
with another number of fields than its header, or a metric's column missing), `cannot write`,
and `internal error` (a bug of this script: the exception and where; ROVSMC_PLOT_DEBUG=1
raises it with its traceback). Exit status: 0 ok, 1 cannot write or an internal error, 2 bad
input or a missing module.
"""
import math
import os
import sys
import traceback

sys.dont_write_bytecode = True   # no __pycache__ in the source tree or the install directory

try:
    from rovsmc_data import (EXIT_INPUT, EXIT_OK, EXIT_OUTPUT, InputError, OutputError,
                             ColumnMismatch, atomic_write, load_study,
                             make_dir, study_number)
except ImportError as e:   # the script was copied without its module
    print(f"rovsmc_study_plot.py: error: missing Python module: {e}: rovsmc_data.py must be "
          "next to rovsmc_study_plot.py (cmake --install puts it in share/rovsmc)",
          file=sys.stderr)
    sys.exit(2)   # as for a missing numpy: the installation, not the data

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # pragma: no cover
    sys.stderr.write(f"rovsmc_study_plot.py: error: missing Python module: {e} (interpreter "
                     f"{sys.executable}; install python3-matplotlib: scripts/install-deps)\n")
    sys.exit(EXIT_INPUT)

# name in the figure, label, the metric (its runs.csv columns: every component), log scale
METRICS = [
    ("tracking_rms", "tracking RMS, max over DOF [m, rad]", "tracking_rms", True),
    ("tracking_max", "tracking max, max over DOF [m, rad]", "tracking_max", True),
    ("chattering", "chattering: TV(tau)/s, max over DOF [N/s]", "tau_total_variation", True),
    ("velocity_estimate_rms", "velocity estimate RMS, max over DOF [m/s, rad/s]",
     "velocity_estimate_rms", True),
    ("control_energy", "control energy [N^2 s]", "control_energy", False),
    ("saturation_fraction", "saturation fraction", "saturation_fraction", False),
]


RUNS_CSV = "runs.csv"   # set by main to the path read, for messages
HEADER = []             # set by main to runs.csv's column names


def metric_columns(summary, header, name):
    """The runs.csv columns of metric `name`, by name: from summary.json's metric_schema when
    it is there (a scalar is the column NAME, any other NAME_COMPONENT per component), else
    the header's columns NAME or NAME_*."""
    for entry in summary.get("metric_schema") or []:
        if isinstance(entry, dict) and entry.get("name") == name:
            components = entry.get("components") or []
            columns = [f"{name}_{c}" for c in components] if components else [name]
            break
    else:
        columns = [name] if name in header else [h for h in header if h.startswith(name + "_")]
    missing = [c for c in columns if c not in header] or ([] if columns else [name])
    if missing:
        raise ColumnMismatch(f"{RUNS_CSV}:1: no column '{missing[0]}' "
                         f"(metric {name}; summary.json's metric_schema names it)")
    return columns


def short_label(text):
    """A category's tick label: a file path by its name (a vehicle file's stem), else as is."""
    if "/" in text or text.endswith((".yaml", ".yml")):
        name = text.rstrip("/").rsplit("/", 1)[-1]
        return name.rsplit(".", 1)[0] if name.endswith((".yaml", ".yml")) else name
    return text


def is_number_text(text):
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


def metric(row, columns):
    return max(study_number(RUNS_CSV, row, c) for c in columns)


def save(fig, out):
    atomic_write(out, lambda p: fig.savefig(p, format="png", dpi=110))
    plt.close(fig)


def boxplots(rows, summary, out, controllers):
    fig, axes = plt.subplots(2, 3, figsize=(13, 7.5))
    for ax, (name, label, metric_name, log) in zip(axes.flat, METRICS):
        columns = metric_columns(summary, HEADER, metric_name)
        data = []
        for c in controllers:
            values = [metric(r, columns) for r in rows if r["controller"] == c and r["status"] == "ok"]
            data.append(values if values else [np.nan])
        ax.boxplot(data, whis=(5, 95), showfliers=True, flierprops={"markersize": 2, "alpha": 0.4})
        ax.set_xticks(range(1, len(controllers) + 1), controllers)
        if log and all(np.nanmin(d) > 0 for d in data if np.isfinite(d).any()):
            ax.set_yscale("log")
        ax.set_title(label, fontsize=9)
        # summary.json's spec_metrics: the metric each threshold bounds (the study's declaration)
        spec = summary.get("spec", {})
        for threshold, bounded in (summary.get("spec_metrics") or {}).items():
            if bounded == metric_name and threshold in spec:
                ax.axhline(spec[threshold], color="tab:red", linestyle="--", linewidth=1,
                           label="spec")
                ax.legend(fontsize=8, loc="best")
        ax.grid(True, axis="y", alpha=0.3)
    rates = ", ".join(
        f"{c}: {100 * summary['controllers'][c]['success_rate']:.1f} %"
        for c in controllers if summary["controllers"][c]["success_rate"] is not None)
    fig.suptitle(f"{summary['study']}: {summary['samples']} samples; success rate vs spec: {rates}",
                 fontsize=10)
    fig.tight_layout()
    save(fig, out)


def sweep_figure(rows, summary, out, controllers):
    keys = summary["sweep"]
    columns = metric_columns(summary, HEADER, METRICS[0][2])

    def grid_values(key):
        seen = []
        for r in rows:
            if r[key] not in seen:
                seen.append(r[key])
        return seen

    axes_values = [grid_values(k) for k in keys]
    grids = {}
    for c in controllers:
        if len(keys) == 2:
            z = np.full((len(axes_values[0]), len(axes_values[1])), np.nan)
            for i, a in enumerate(axes_values[0]):
                for j, b in enumerate(axes_values[1]):
                    v = [metric(r, columns) for r in rows if r["controller"] == c
                         and r["status"] == "ok" and r[keys[0]] == a and r[keys[1]] == b]
                    if v:
                        z[i, j] = np.median(v)
        else:
            z = np.array([np.median(v) if v else np.nan for v in (
                [metric(r, columns) for r in rows if r["controller"] == c and r["status"] == "ok"
                 and r[keys[0]] == a] for a in axes_values[0])])
        grids[c] = z
    finite = np.concatenate([g[np.isfinite(g) & (g > 0)].ravel() for g in grids.values()])
    vmin, vmax = (np.log10(finite.min()), np.log10(finite.max())) if finite.size else (None, None)
    fig, axes = plt.subplots(1, len(controllers), figsize=(4.6 * len(controllers), 4.2),
                             squeeze=False)
    image = None
    for ax, c in zip(axes[0], controllers):
        z = grids[c]
        if len(keys) == 2:
            image = ax.imshow(np.log10(z), origin="lower", aspect="auto", cmap="viridis",
                              vmin=vmin, vmax=vmax)
            for i in range(z.shape[0]):
                for j in range(z.shape[1]):
                    if np.isfinite(z[i, j]):
                        ax.text(j, i, f"{1000 * z[i, j]:.1f}", ha="center", va="center",
                                fontsize=6, color="white")
            ax.set_xticks(range(len(axes_values[1])), axes_values[1], fontsize=7, rotation=45)
            ax.set_yticks(range(len(axes_values[0])), axes_values[0], fontsize=7)
            ax.set_xlabel(keys[1], fontsize=8)
            ax.set_ylabel(keys[0], fontsize=8)
        else:
            labels = axes_values[0]
            numeric = all(is_number_text(a) for a in labels)
            positions = [float(a) for a in labels] if numeric else list(range(len(labels)))
            ax.semilogy(positions, z, "o-" if numeric else "o")
            if not numeric:   # e.g. vehicle: polaris, bluerov2_heavy, ../my_rov.yaml
                ax.set_xticks(positions, [short_label(a) for a in labels], fontsize=7,
                              rotation=30)
                ax.set_xlim(-0.5, len(labels) - 0.5)
            ax.set_xlabel(keys[0], fontsize=8)
            ax.set_ylabel("median tracking RMS, max over DOF [m, rad]", fontsize=8)
            ax.grid(True, alpha=0.3)
        ax.set_title(c)
    if image is not None:
        fig.colorbar(image, ax=list(axes[0]), label="log10 median max-DOF tracking RMS "
                     "(cells: mm, mrad)")
        fig.suptitle(f"{summary['study']}: median over the ok runs of each grid point", fontsize=10)
    else:
        fig.tight_layout()
    save(fig, out)


def main(argv):
    global RUNS_CSV, HEADER
    args = [a for a in argv[1:] if not a.startswith("--")]
    quiet = "--quiet" in argv
    if len(args) != 1:
        sys.stderr.write(__doc__)
        return EXIT_INPUT
    directory = args[0]
    try:
        RUNS_CSV, HEADER, rows, summary = load_study(directory)
        controllers = list(summary["controllers"].keys())
        figures = os.path.join(directory, "figures")
        make_dir(figures)
        written = [os.path.join(figures, "study_boxplots.png")]
        boxplots(rows, summary, written[0], controllers)
        if summary.get("sweep"):
            written.append(os.path.join(figures, "study_sweep.png"))
            sweep_figure(rows, summary, written[-1], controllers)
    except InputError as e:
        kind = "column mismatch" if isinstance(e, ColumnMismatch) else "bad input"
        sys.stderr.write(f"rovsmc_study_plot.py: error: {kind}: {e}\n")
        return EXIT_INPUT
    except OutputError as e:
        sys.stderr.write(f"rovsmc_study_plot.py: error: cannot write: {e}\n")
        return EXIT_OUTPUT
    except Exception as e:   # a bug here, not bad data: say what and where, in one line
        if os.environ.get("ROVSMC_PLOT_DEBUG"):
            raise
        where = traceback.extract_tb(e.__traceback__)[-1]
        sys.stderr.write(f"rovsmc_study_plot.py: error: internal error: {type(e).__name__}: {e} "
                         f"(at {os.path.basename(where.filename)}:{where.lineno}, reading "
                         f"{directory}; ROVSMC_PLOT_DEBUG=1 for the traceback)\n")
        return EXIT_OUTPUT   # as rovsmc_plot.py's internal error
    if not quiet:
        print("wrote " + ", ".join(written))
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main(sys.argv))
