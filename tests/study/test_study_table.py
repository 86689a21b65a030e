#!/usr/bin/env python3
"""python/rovsmc_study_table.py on a hand-written study directory: the median per controller and
per value of --by over the ok runs only, NAME_max over the DOF, --scale, the row order of
runs.csv, and exit 2 naming the file for a missing column or a malformed number.

    test_study_table.py SCRIPT
"""

import os
import subprocess
import sys
import tempfile

HEADER = ("sample,sensor.noise_std,controller,status,reason,"
          "tracking_rms_x,tracking_rms_y,tracking_rms_z,tracking_rms_psi,control_energy")
ROWS = [
    "0,0,a,ok,,0.001,0.002,0.003,0.004,10",
    "0,0,b,ok,,0.010,0.020,0.030,0.040,20",
    "1,0,a,ok,,0.003,0.001,0.001,0.001,30",
    "1,0,b,diverged,t = 1,,,,,",
    "2,0.5,a,ok,,0.005,0.005,0.009,0.005,50",
    "2,0.5,b,ok,,0.001,0.001,0.001,0.001,60",
]
SUMMARY = '{"study": "t.yaml", "samples": 3, "controllers": ["a", "b"]}\n'


def run(script, *args):
    p = subprocess.run([sys.executable, script, *args], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def write(d, rows):
    with open(os.path.join(d, "runs.csv"), "w") as f:
        f.write("\n".join([HEADER] + rows) + "\n")
    with open(os.path.join(d, "summary.json"), "w") as f:
        f.write(SUMMARY)


def check(cond, what):
    if not cond:
        print("FAIL:", what)
        sys.exit(1)


def main(script):
    with tempfile.TemporaryDirectory() as d:
        write(d, ROWS)
        rc, out, err = run(script, d, "--by", "sensor.noise_std", "--scale", "1000",
                           "tracking_rms_x", "tracking_rms_max", "control_energy")
        check(rc == 0, f"exit {rc}: {err}")
        lines = out.splitlines()
        check(lines[0] == "| sensor.noise_std | controller | ok runs | tracking_rms_x | "
              "tracking_rms_max | control_energy |", lines[0])
        # a at 0: x 1, 3 -> 2; max over DOF 4, 3 -> 3.5; energy 10, 30 -> 20 (x 1000).
        # b at 0: the diverged run is left out: one ok run.
        check(lines[2:] == ["| 0 | a | 2 | 2 | 3.5 | 2e+04 |",
                            "| 0 | b | 1 | 10 | 40 | 2e+04 |",
                            "| 0.5 | a | 1 | 5 | 9 | 5e+04 |",
                            "| 0.5 | b | 1 | 1 | 1 | 6e+04 |"], "\n".join(lines))
        rc, out, err = run(script, d, "tracking_rms_y")
        check(rc == 0 and out.splitlines()[2:] == ["| a | 3 | 0.002 |", "| b | 2 | 0.0105 |"],
              out + err)
        rc, out, err = run(script, d, "tracking_rms_q")
        check(rc == 2 and "runs.csv:1: no column 'tracking_rms_q'" in err and out == "",
              f"{rc} {out} {err}")
        rc, out, err = run(script, d, "--by", "nope", "control_energy")
        check(rc == 2 and "no column 'nope'" in err, f"{rc} {err}")
        write(d, ROWS[:1] + ["1,0,a,ok,,0.003,x,0.001,0.001,30"])
        rc, out, err = run(script, d, "tracking_rms_max")
        check(rc == 2 and "runs.csv:3: malformed: column 'tracking_rms_y'" in err,
              f"{rc} {err}")
    print("ok")


if __name__ == "__main__":
    main(sys.argv[1])
