"""`rovsmc paper` and `rovsmc plot` end to end (issue: reproduce the paper from one command).

Run by ctest as: python3 test_paper.py ROVSMC_EXECUTABLE. Uses a shortened scenario (20 s,
settling after 10 s, log rows every 10 ms) so that the six runs and 17 figures take seconds.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from rovsmc_report import verdicts  # noqa: E402  (claim letter -> verdict, from report.md)

CLI = None
SHORT = ["--set", "simulation.duration=20", "--set", "simulation.settling_time=10",
         "--set", "simulation.log_interval=0.01"]
FIGURES = [f"fig{n:02d}" for n in range(3, 20)]
RUNS = ["antsmc", "ntsmc", "smc", "antsmc_bl", "ntsmc_bl", "smc_bl"]


def rovsmc(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True)


def fmt(v):
    """The report's number format (4 significant digits, null as an em dash)."""
    return "—" if v is None else f"{v:.4g}"


class Paper(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="rovsmc_paper_")
        cls.out = os.path.join(cls.tmp, "paper")
        cls.result = rovsmc("paper", "-q", *SHORT, "--out", cls.out)
        # The same with switching gains far too small for the fixed-gain controllers: NTSMC and
        # SMC then chatter little, so ANTSMC is no longer ten times smoother (claim f).
        cls.weak_out = os.path.join(cls.tmp, "weak")
        cls.weak = rovsmc("paper", "-q", *SHORT, "--set", "controllers.ntsmc.law.gain=0.01",
                          "--set", "controllers.smc.law.gain=0.01", "--out", cls.weak_out)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def read(self, *parts):
        with open(os.path.join(self.out, *parts), encoding="utf-8") as f:
            return f.read()

    def test_exits_zero_and_writes_the_layout(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        for run in RUNS:
            self.assertTrue(os.path.isfile(os.path.join(self.out, "data", run + ".csv")), run)
        for name in ("metrics.json", "report.md"):
            self.assertTrue(os.path.isfile(os.path.join(self.out, name)), name)
        leftovers = [f for _, _, files in os.walk(self.out) for f in files if ".tmp" in f]
        self.assertEqual(leftovers, [])

    def test_all_figures_are_valid_non_blank_png_and_svg(self):
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.image as mpimg
        import numpy as np
        for fig in FIGURES:
            png = os.path.join(self.out, "figures", fig + ".png")
            with open(png, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", fig)
            pixels = mpimg.imread(png)
            self.assertGreater(pixels.shape[0], 400, fig)
            self.assertGreater(pixels.shape[1], 400, fig)
            # Non-blank: a real plot has many distinct pixel values, not one background colour.
            rgb = pixels[..., :3].reshape(-1, 3)
            self.assertGreater(float(rgb.std()), 0.05, fig)
            self.assertGreater(len(np.unique(rgb[::7], axis=0)), 50, fig)
            svg = os.path.join(self.out, "figures", fig + ".svg")
            root = ET.parse(svg).getroot()
            self.assertTrue(root.tag.endswith("svg"), fig)
            self.assertGreater(len(list(root.iter())), 100, fig)

    def test_report_numbers_equal_metrics_json(self):
        metrics = json.loads(self.read("metrics.json"))["controllers"]
        report = self.read("report.md")
        section = report[report.index("## Metrics per controller"):]
        rows = {}
        metric = None
        for line in section.splitlines():
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) < 3 or not cells[1].startswith("`") or cells[0] == "metric":
                continue  # not a metrics row, or the header of a scalar table
            if cells[0]:
                metric = cells[0].split("`")[1]
            rows[(metric, cells[1].strip("`"))] = cells[2:]
        checked = 0
        for run, m in metrics.items():
            for key, value in m.items():
                # Every object is a per-axis metric but the fault record and the sampling
                # mode (how the controller ran, not a number of the run).
                if isinstance(value, dict) and key not in ("fault", "sampling"):
                    self.assertIn((key, run), rows, f"{key} of {run} missing from report.md")
                    self.assertEqual(rows[(key, run)], [fmt(v) for v in value.values()],
                                     f"{key} of {run}")
                    checked += len(value)
        self.assertGreater(checked, 6 * 40)
        # Scalars: control energy and saturation fraction per run.
        for run, m in metrics.items():
            for key in ("control_energy", "saturation_fraction"):
                pattern = rf"^\| `{key}`[^|]*\|(.*)$"
                lines = [l for l in section.splitlines() if re.match(pattern, l)]
                self.assertTrue(any(f"| {fmt(m[key])} |" in l + " " for l in lines), (key, run))

    def test_claims_hold_on_the_paper_scenario(self):
        v = verdicts(self.read("report.md"))
        self.assertEqual(sorted(v), list("abcdefg"))
        self.assertEqual(v["a"], "holds")
        self.assertEqual(v["f"], "holds")

    def test_a_scenario_that_breaks_a_claim_flips_its_verdict(self):
        self.assertEqual(self.weak.returncode, 0, self.weak.stderr)
        with open(os.path.join(self.weak_out, "report.md"), encoding="utf-8") as f:
            weak = verdicts(f.read())
        self.assertEqual(weak["f"], "does not hold")
        self.assertEqual(weak["a"], "holds")  # the observers are untouched

    def test_plot_redraws_the_same_figures_from_the_csvs(self):
        copy = os.path.join(self.tmp, "replot")
        shutil.copytree(self.out, copy)
        shutil.rmtree(os.path.join(copy, "figures"))
        os.remove(os.path.join(copy, "report.md"))
        r = rovsmc("plot", "-q", copy)
        self.assertEqual(r.returncode, 0, r.stderr)
        for fig in FIGURES:
            for ext in (".png", ".svg"):
                with open(os.path.join(self.out, "figures", fig + ext), "rb") as a, \
                        open(os.path.join(copy, "figures", fig + ext), "rb") as b:
                    self.assertEqual(a.read(), b.read(), fig + ext)
        with open(os.path.join(copy, "report.md"), encoding="utf-8") as f:
            self.assertEqual(f.read(), self.read("report.md"))

    def test_plot_of_a_directory_without_data_is_bad_input(self):
        r = rovsmc("plot", os.path.join(self.tmp, "nothing-here"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("nothing-here", r.stderr)


if __name__ == "__main__":
    CLI = sys.argv.pop(1)
    unittest.main(verbosity=2)
