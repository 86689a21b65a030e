"""`rovsmc compare` and `rovsmc plot --compare` end to end: the figures and report.md.

Run by ctest as: python3 test_compare.py ROVSMC_EXECUTABLE (Debian's python3 with matplotlib:
the CLI draws the figures with it). A short Heavy scenario (4 s, settling after 2 s, log rows
every 10 ms) keeps the two runs and their figures to seconds.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True
SOURCE_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")

CLI = None
CONTROLLERS = ["pid", "antsmc"]
SHORT = ["--scenario", os.path.join(SOURCE_DIR, "scenarios", "bluerov2_heavy.yaml"),
         "--set", "simulation.duration=4", "--set", "simulation.settling_time=2",
         "--set", "simulation.log_interval=0.01"]
FIGURES = ["tracking", "estimate_errors"] + [f"thrusters_{c}" for c in CONTROLLERS]
COMPARED = ["tracking_rms", "tracking_max", "convergence_time", "velocity_estimate_rms",
            "observer_convergence_time", "tau_total_variation"]


def rovsmc(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True)


def fmt(v):
    """The report's number format (4 significant digits, null as an em dash)."""
    return "—" if v is None else f"{v:.4g}"


def figure_bytes(directory):
    out = {}
    for name in sorted(os.listdir(os.path.join(directory, "figures"))):
        with open(os.path.join(directory, "figures", name), "rb") as f:
            out[name] = f.read()
    return out


class Compare(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="rovsmc_compare_")
        cls.out = os.path.join(cls.tmp, "heavy")
        args = [a for c in CONTROLLERS for a in ("--controller", c)]
        cls.result = rovsmc("compare", *SHORT, *args, "--out", cls.out)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def report(self):
        with open(os.path.join(self.out, "report.md"), encoding="utf-8") as f:
            return f.read()

    def metrics(self):
        with open(os.path.join(self.out, "metrics.json"), encoding="utf-8") as f:
            return json.load(f)

    def test_exits_zero_and_says_what_it_wrote(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertIn("wrote " + os.path.join(self.out, "report.md"), self.result.stdout)
        for c in CONTROLLERS:
            self.assertTrue(os.path.isfile(os.path.join(self.out, c + ".csv")), c)

    def test_every_figure_is_a_png_and_an_svg(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        names = sorted(os.listdir(os.path.join(self.out, "figures")))
        self.assertEqual(names, sorted(f"{f}.{e}" for f in FIGURES for e in ("png", "svg")))
        for f in FIGURES:
            with open(os.path.join(self.out, "figures", f + ".png"), "rb") as png:
                self.assertEqual(png.read(8), b"\x89PNG\r\n\x1a\n", f)
            with open(os.path.join(self.out, "figures", f + ".svg"), encoding="utf-8") as svg:
                self.assertIn("<svg", svg.read(2000), f)

    def test_report_has_a_row_per_controller_with_metrics_jsons_numbers(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        text = self.report()
        m = self.metrics()
        rows = {}
        for line in text.splitlines():
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if cells and re.fullmatch(r"`[A-Za-z0-9_-]+`", cells[0]):
                rows[cells[0].strip("`")] = cells[1:]
        self.assertEqual(list(rows), CONTROLLERS)
        for c in CONTROLLERS:
            self.assertEqual(rows[c][0], "ok", c)
            run = m["controllers"][c]
            expected = [" / ".join(fmt(v) for v in run[k].values()) for k in COMPARED]
            self.assertEqual(rows[c][1:], expected, c)

    def test_report_links_every_figure(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        links = re.findall(r"\]\((figures/[^)]+)\)", self.report())
        self.assertEqual(links, [f"figures/{f}.png" for f in FIGURES])
        for link in links:
            self.assertTrue(os.path.isfile(os.path.join(self.out, link)), link)

    def test_plot_compare_redraws_the_same_bytes(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        before, report = figure_bytes(self.out), self.report()
        redrawn = os.path.join(self.tmp, "redrawn")
        shutil.copytree(self.out, redrawn)
        shutil.rmtree(os.path.join(redrawn, "figures"))
        os.remove(os.path.join(redrawn, "report.md"))
        r = subprocess.run([CLI, "plot", "--compare", "-q", redrawn], capture_output=True,
                           text=True, env=dict(os.environ, ROVSMC_PLOT_JOBS="1"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(figure_bytes(redrawn), before)
        with open(os.path.join(redrawn, "report.md"), encoding="utf-8") as f:
            self.assertEqual(f.read(), report)

    def test_no_plots_writes_no_figures_and_no_report(self):
        out = os.path.join(self.tmp, "no_plots")
        r = rovsmc("compare", *SHORT, "--controller", "pid", "--controller", "smc", "--no-plots",
                   "-q", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sorted(os.listdir(out)), ["metrics.json", "pid.csv", "smc.csv"])

    def test_plot_compare_of_a_paper_output_is_bad_input(self):
        paper = os.path.join(self.tmp, "paper_like")
        os.makedirs(os.path.join(paper, "data"))
        r = rovsmc("plot", "--compare", paper)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("the output of `rovsmc paper`", r.stderr)


if __name__ == "__main__":
    CLI = sys.argv.pop(1)
    unittest.main(verbosity=2)
