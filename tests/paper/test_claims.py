"""The paper's claims (a)-(g) (Section IV, Figs. 3-19) on the full 50-s paper scenario.

Run by ctest as: python3 test_claims.py ROVSMC_EXECUTABLE ROVSMC_PLOT_SCRIPT. The claims are
judged in one place, python/rovsmc_report.py (its thresholds, criteria and verdicts, the same
that report.md shows); this test asserts its verdicts on the six runs of `rovsmc paper`, and
that a verdict flips when the numbers it judges are broken. The figures are not drawn here
(tests/paper/test_paper.py checks them on a shorter scenario): `rovsmc paper` runs its figure
script with $ROVSMC_PYTHON, set to `true`, and the report is written with --report-only.
"""
import copy
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

CLI = None
SCRIPT = None
sys.dont_write_bytecode = True


def report(directory):
    """Runs the report of `directory`; returns (exit status, stderr, claim letter -> verdict)."""
    r = subprocess.run([sys.executable, SCRIPT, directory, "--report-only", "-q"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        return r.returncode, r.stderr, {}
    with open(os.path.join(directory, "report.md"), encoding="utf-8") as f:
        return 0, r.stderr, rovsmc_report.verdicts(f.read())


class PaperClaims(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="rovsmc_claims_")
        cls.out = os.path.join(cls.tmp, "paper")
        env = dict(os.environ, ROVSMC_PYTHON="true")   # the six runs, no figures
        cls.paper = subprocess.run([CLI, "paper", "-q", "--out", cls.out], capture_output=True,
                                   text=True, env=env)
        cls.status, cls.stderr, cls.verdicts = report(cls.out)
        if cls.paper.returncode == 0:
            cls.metrics, cls.runs = rovsmc_data.load_paper(cls.out, np)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def broken(self, edit=None, run=None, row=None, column=None, value=None):
        """The verdicts of the paper's runs with metrics.json changed by `edit`, or with
        data/<run>.csv's `column` (by name) set to `value(old)` on data row `row`: judged in
        this process by the report's own code, on copies of what the script read."""
        metrics = copy.deepcopy(self.metrics)
        runs = dict(self.runs)
        if edit is not None:
            edit(metrics.data["controllers"])
        if run is not None:
            changed = copy.copy(runs[run])
            changed.a = changed.a.copy()
            k = changed.col[column]
            changed.a[row, k] = value(changed.a[row, k])
            changed.t = changed.a[:, changed.col["t"]]
            runs[run] = changed
        return rovsmc_report.verdicts(rovsmc_report.Report(np, metrics, runs).build())

    def test_every_run_completes_and_the_report_is_written(self):
        self.assertEqual(self.paper.returncode, 0, self.paper.stderr)
        self.assertEqual(self.status, 0, self.stderr)

    def test_all_seven_claims_hold_on_the_paper_scenario(self):
        self.assertEqual(self.verdicts, {c: "holds" for c in "abcdefg"})

    def test_a_slow_observer_breaks_claim_a_only(self):
        def edit(c):
            c["smc_bl"]["observer_convergence_time"]["z"] = 0.15   # above the 0.1 s limit
        v = self.broken(edit)
        self.assertEqual(v["a"], "does not hold")
        self.assertEqual([k for k in v if v[k] != "holds"], ["a"])

    def test_a_velocity_error_spike_after_one_second_breaks_claim_b(self):
        # Data row 1500 is t = 1.5 s (log interval 1 ms); 0.06 is above the 0.05 limit.
        v = self.broken(run="ntsmc", row=1500, column="w_hat", value=lambda w: w + 0.06)
        self.assertEqual(v["b"], "does not hold")

    def test_a_jump_in_antsmcs_early_velocity_estimate_breaks_claim_c(self):
        # A 0.05 m/s spike at t = 0.5 s adds 0.1 to the total variation of w_hat over [0, 2] s.
        v = self.broken(run="antsmc", row=500, column="w_hat", value=lambda w: w + 0.05)
        self.assertEqual(v["c"], "does not hold")

    def test_an_adaptive_gain_not_starting_at_zero_breaks_claim_e(self):
        v = self.broken(run="antsmc", row=0, column="gamma2_y", value=lambda g: 0.01)
        self.assertEqual(v["e"], "does not hold")

    def test_ntsmc_as_slow_as_smc_breaks_claim_d(self):
        def edit(c):
            c["ntsmc"]["convergence_time"]["y"] = 0.6 * c["smc"]["convergence_time"]["y"]
        self.assertEqual(self.broken(edit)["d"], "does not hold")

    def test_ntsmc_only_five_times_rougher_breaks_claim_f(self):
        def edit(c):
            c["ntsmc"]["tau_total_variation"]["psi"] = 5 * c["antsmc"]["tau_total_variation"]["psi"]
        self.assertEqual(self.broken(edit)["f"], "does not hold")

    def test_a_fivefold_boundary_layer_reduction_for_smc_breaks_claim_g(self):
        def edit(c):
            c["smc_bl"]["tau_total_variation"]["x"] = c["smc"]["tau_total_variation"]["x"] / 5
        self.assertEqual(self.broken(edit)["g"], "does not hold")

    def test_a_slower_terminal_controller_with_boundary_layer_breaks_claim_g(self):
        def edit(c):
            c["antsmc_bl"]["convergence_time"]["x"] = 0.9 * c["smc_bl"]["convergence_time"]["x"]
        self.assertEqual(self.broken(edit)["g"], "does not hold")


if __name__ == "__main__":
    CLI = sys.argv.pop(1)
    SCRIPT = sys.argv.pop(1)
    sys.path.insert(0, os.path.dirname(os.path.abspath(SCRIPT)))
    import numpy as np  # noqa: E402
    import rovsmc_data  # noqa: E402
    import rovsmc_report  # noqa: E402
    unittest.main(verbosity=2)
