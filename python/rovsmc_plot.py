#!/usr/bin/env python3
"""Figures 3-19 and the claims report of Wang, Gu, Gao, Zhu, from the output of `rovsmc paper`;
or the figures of each run of a `rovsmc run` output.

Usage: rovsmc_plot.py DIR [--compare] [--figures-only | --report-only] [--quiet]

A DIR without data/ but with metrics.json is the output of `rovsmc run` (DIR/NAME.csv per
controller): for each completed run NAME it writes DIR/figures/tracking_NAME, positions_NAME,
velocities_NAME (the observer's estimates), tau_NAME (the body force) and thrusters_NAME (each
thruster scaled to its own signal, its limits dashed when in view), as PNG and SVG; no report.
With --compare (the output of `rovsmc compare`, laid out as `rovsmc run`'s) it writes instead
the runs overlaid, DIR/figures/tracking and estimate_errors, and thrusters_NAME per run, and
DIR/report.md: one table of every controller's metrics (rovsmc_report.Comparison).

Reads DIR/metrics.json and DIR/data/<run>.csv for the six runs antsmc, ntsmc, smc (sgn
switching) and antsmc_bl, ntsmc_bl, smc_bl (boundary layer, eq. 65). Writes
DIR/figures/figNN.png and figNN.svg (NN = 03..19) unless --report-only, and DIR/report.md
unless --figures-only. The number of thrusters N is that of the CSVs' columns u1..uN; for a
vehicle other than the paper's, Figs. 11-14 and 16-19 (POLARIS's u1-u4 and u5) are replaced by
DIR/figures/thrusters_<run>.png and .svg, and the report applies the claims' criteria without
judging the paper's claims (python/README.md). Every file is written to a temporary in the same directory and renamed
into place. The same input gives byte-identical output.

The work is done by three modules next to this script: rovsmc_data (reading the inputs,
writing files), rovsmc_figures (the figures) and rovsmc_report (the claims and report.md).

Exit status: 0 ok; 1 an output cannot be written; 2 bad input (usage, missing or malformed file,
numpy/matplotlib missing).

Only the standard library, numpy and matplotlib (Debian: python3-matplotlib) are used.
"""

import argparse
import os
import sys

sys.dont_write_bytecode = True   # no __pycache__ in the source tree or the install directory

try:
    from rovsmc_data import EXIT_INPUT, EXIT_OK, EXIT_OUTPUT, InputError, OutputError
    from rovsmc_data import is_run_output, load_paper, load_run, write_text
except ImportError as e:   # the script was copied without its modules
    print(f"rovsmc_plot: error: {e}: rovsmc_data.py, rovsmc_figures.py and rovsmc_report.py "
          "must be next to rovsmc_plot.py (cmake --install puts them in share/rovsmc)",
          file=sys.stderr)
    sys.exit(2)   # as for a missing numpy: the installation, not the data

PROG = "rovsmc_plot"


def main(argv):
    parser = argparse.ArgumentParser(
        prog="rovsmc_plot.py",
        description="Draw Figs. 3-19 of Wang, Gu, Gao, Zhu and write the claims report from the "
                    "output of `rovsmc paper` (DIR/metrics.json, DIR/data/*.csv), or the "
                    "figures of each run of `rovsmc run` (DIR/metrics.json, DIR/NAME.csv).")
    parser.add_argument("dir", metavar="DIR",
                        help="output directory of `rovsmc paper` or `rovsmc run`")
    only = parser.add_mutually_exclusive_group()
    only.add_argument("--figures-only", action="store_true", help="do not write DIR/report.md")
    only.add_argument("--report-only", action="store_true", help="do not draw the figures")
    parser.add_argument("--compare", action="store_true",
                        help="DIR is the output of `rovsmc compare`: the runs overlaid and a "
                             "report.md comparing them")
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
    import rovsmc_figures
    import rovsmc_report

    rovsmc_figures.setup(matplotlib)
    try:
        if args.compare:
            if not is_run_output(args.dir):
                raise InputError(f"{args.dir}: no metrics.json beside NAME.csv (the layout of "
                                 "`rovsmc compare --out DIR`)"
                                 + (", but data/: the output of `rovsmc paper`"
                                    if os.path.isdir(os.path.join(args.dir, "data")) else ""))
            metrics, runs = load_run(args.dir, np)
            plotter = rovsmc_figures.Plotter(np, plt, matplotlib, args.dir, metrics, runs,
                                             args.quiet, layout="compare")
            if not args.report_only:
                plotter.all()
            if not args.figures_only:
                path = os.path.join(args.dir, "report.md")
                write_text(path, rovsmc_report.Comparison(metrics, plotter.names()).build())
                if not args.quiet:
                    print(f"{PROG}: wrote {path}", flush=True)
            return EXIT_OK
        if is_run_output(args.dir):
            # `rovsmc run`: the figures of each run; the report judges the paper's six runs.
            if args.report_only:
                raise InputError(f"{args.dir}: the output of `rovsmc run` has no report (the "
                                 "report judges the six runs of `rovsmc paper`)")
            metrics, runs = load_run(args.dir, np)
            rovsmc_figures.Plotter(np, plt, matplotlib, args.dir, metrics, runs, args.quiet,
                                   layout="run").all()
            return EXIT_OK
        metrics, runs = load_paper(args.dir, np)
        if not args.report_only:
            rovsmc_figures.Plotter(np, plt, matplotlib, args.dir, metrics, runs, args.quiet).all()
        if not args.figures_only:
            path = os.path.join(args.dir, "report.md")
            write_text(path, rovsmc_report.Report(np, metrics, runs).build())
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
