#!/usr/bin/env python3
"""Markdown table of a study's runs.csv: per controller (and per value of a swept or drawn
key), the median over the ok runs of the columns named, times a scale.

    rovsmc_study_table.py DIR [--by KEY] [--scale S] [--digits N] COLUMN...

COLUMN is a runs.csv column (tracking_rms_x, velocity_estimate_rms_u, ...; docs/studies.md), or
NAME_max for the max over a per-DOF metric's four components (tracking_rms_max). Standard
library only; reads runs.csv through rovsmc_data.load_study. Exit 2 on bad input.
"""

import argparse
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rovsmc_data as data  # noqa: E402

DOF_COMPONENTS = set(data.DOF + data.NU)   # the per-DOF metrics' components


def value(path, header, row, column):
    if column.endswith("_max") and column not in header:
        base = column[: -len("_max")]
        parts = [h for h in header if h.startswith(base + "_")
                 and h[len(base) + 1:] in DOF_COMPONENTS]
        if not parts:
            raise data.ColumnMismatch(f"{path}:1: no column '{column}' or '{base}_x' ...")
        return max(data.study_number(path, row, p) for p in parts)
    return data.study_number(path, row, column)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("columns", nargs="+")
    ap.add_argument("--by", help="a key column of runs.csv (a sweep or vary key)")
    ap.add_argument("--scale", type=float, default=1.0)
    ap.add_argument("--digits", type=int, default=3, help="significant digits")
    args = ap.parse_args(argv)
    try:
        path, header, rows, summary = data.load_study(args.dir)
        if args.by and args.by not in header:
            raise data.ColumnMismatch(f"{path}:1: no column '{args.by}'")
        groups = {}
        for row in rows:
            if row["status"] != "ok":
                continue
            key = (row[args.by] if args.by else "", row["controller"])
            groups.setdefault(key, []).append(
                [value(path, header, row, c) * args.scale for c in args.columns])
    except data.InputError as e:
        print(f"rovsmc_study_table.py: error: {e}", file=sys.stderr)
        return data.EXIT_INPUT
    first = ([args.by] if args.by else []) + ["controller", "ok runs"]
    print("| " + " | ".join(first + args.columns) + " |")
    print("|" + "---|" * len(first) + "---:|" * len(args.columns))
    for (by, controller), values in groups.items():
        medians = [statistics.median(col) for col in zip(*values)]
        cells = ([by] if args.by else []) + [controller, str(len(values))]
        cells += [f"{m:.{args.digits}g}" for m in medians]
        print("| " + " | ".join(cells) + " |")
    return data.EXIT_OK


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
