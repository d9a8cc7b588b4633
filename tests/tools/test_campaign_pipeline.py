"""The study pipeline end to end: tools/campaign on the tiny campaign (2 samples of 80 grains),
then tools/analyze_campaign and tools/plot_sample on it; every file written, every table value
finite and physical, and a second tools/campaign run skips both samples.

    GRANULA_BINARY=build/granula /usr/bin/python3 -m unittest tests/tools/test_campaign_pipeline.py

Environment: GRANULA_BINARY (default SOURCE/build/granula), GRANULA_SOURCE_DIR (default: two
folders above this file).
"""
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

SOURCE = os.environ.get("GRANULA_SOURCE_DIR",
                        os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BINARY = os.environ.get("GRANULA_BINARY", os.path.join(SOURCE, "build", "granula"))
CAMPAIGN = os.path.join(SOURCE, "inputs", "study", "campaigns", "tiny.toml")
SAMPLES = ["clump_0.3_dense_1_N80", "hexagon_0.3_loose_1_N80"]
FIGURES = ["eta_vs_eps1", "epsv_vs_eps1", "xi_z_vs_alpha", "friction_vs_alpha", "psi_vs_alpha",
           "ce_vs_alpha", "lambda_vs_alpha", "orientation_clump_dense_0.3", "s2_vs_eps1",
           "strain_maps"]
TEXT = {"tag", "shape", "state", "seeds"}


def run(*cmd):
    p = subprocess.run([str(c) for c in cmd], cwd=SOURCE, capture_output=True, text=True,
                       timeout=600)
    if p.returncode != 0:
        raise AssertionError(f"{' '.join(map(str, cmd))} failed ({p.returncode}):\n"
                             f"{p.stdout}\n{p.stderr}")
    return p.stdout


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def base(column):
    """groups.csv column X_mean / X_std -> X."""
    for suffix in ("_mean", "_std"):
        if column.endswith(suffix):
            return column[: -len(suffix)]
    return column


def physical_range(column):
    """(lo, hi) of a column, inclusive; None when only finiteness is required."""
    c = base(column)
    if c.startswith(("xi_",)):
        return (1e-9, 1 - 1e-9)
    if c in ("z_i", "z_c"):
        return (2.0, 6.0)
    if c == "zg_i":
        return (0.0, 6.0)
    if c.startswith(("eta_p", "eta_t")) and c != "eta_t_slope":
        return (-1 + 1e-12, 1 - 1e-12)
    if c.startswith(("s2_", "s2full_")) and "eps" not in c:
        return (0.0, 1.0)
    if c.startswith("frac_"):
        return (0.0, 1.0)
    if c.startswith("CEpct_"):
        return (0.0, 100.0)
    if c.startswith(("phi_", "psi_")) and c not in ("psi_p_lo", "psi_p_hi"):
        return (-90.0, 90.0)
    if c.startswith(("omega_", "lambda_", "P_", "Pang_")):
        return (0.0, math.inf)
    return None


@unittest.skipUnless(os.access(BINARY, os.X_OK), f"no granula binary at {BINARY}")
class Pipeline(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="granula-pipeline-")
        cls.out = os.path.join(cls.tmp, "tiny")
        cls.first = run(sys.executable, os.path.join(SOURCE, "tools", "campaign"), CAMPAIGN,
                        "--out", cls.out, "--granula", BINARY, "--jobs", "1")
        cls.analysis = os.path.join(cls.tmp, "analysis")
        cls.analyze = run(sys.executable, os.path.join(SOURCE, "tools", "analyze_campaign"),
                          cls.out, "--out", cls.analysis)
        cls.png = os.path.join(cls.tmp, "one.png")
        cls.plot = run(sys.executable, os.path.join(SOURCE, "tools", "plot_sample"),
                       os.path.join(cls.out, SAMPLES[0]), "--out", cls.png)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_samples_ran(self):
        for s in SAMPLES:
            for f in ("done", "series.txt", "orientation.txt"):
                self.assertTrue(os.path.exists(os.path.join(self.out, s, f)), f"{s}/{f}")

    def test_files_written(self):
        expected = [os.path.join(self.analysis, f) for f in ("samples.csv", "groups.csv", "groups.md")]
        for name in FIGURES:
            for ext in ("png", "svg"):
                expected.append(os.path.join(self.analysis, "figures", f"{name}.{ext}"))
        for path in expected:
            self.assertTrue(os.path.getsize(path) > 0, path)
            self.assertIn(path, self.analyze.split("\n"), "analyze_campaign prints what it wrote")
        with open(os.path.join(self.analysis, "figures", "eta_vs_eps1.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_plot_sample(self):
        self.assertEqual(self.plot.strip(), self.png)
        self.assertTrue(os.path.getsize(self.png) > 0)
        self.assertTrue(os.path.getsize(self.png[:-4] + ".svg") > 0)

    def check_table(self, rows):
        checked = 0
        for r in rows:
            for col, text in r.items():
                if col in TEXT:
                    continue
                v = float(text)
                self.assertTrue(math.isfinite(v), f"{r.get('tag', r.get('shape'))}: {col} = {text}")
                rng = physical_range(col)
                if rng and not col.endswith("_std"):
                    self.assertGreaterEqual(v, rng[0], f"{col} = {v}")
                    self.assertLessEqual(v, rng[1], f"{col} = {v}")
                    checked += 1
        return checked

    def test_samples_table(self):
        rows = read_csv(os.path.join(self.analysis, "samples.csv"))
        self.assertEqual(sorted(r["tag"] for r in rows), SAMPLES)
        self.assertGreater(self.check_table(rows), 50)
        for r in rows:
            self.assertLessEqual(float(r["eps_p"]), float(r["eps1_end"]))
            self.assertAlmostEqual(float(r["eps1_end"]), 0.005, delta=2e-4)

    def test_groups_table(self):
        rows = read_csv(os.path.join(self.analysis, "groups.csv"))
        self.assertEqual(sorted((r["shape"], r["state"]) for r in rows),
                         [("clump", "dense"), ("hexagon", "loose")])
        self.check_table(rows)
        with open(os.path.join(self.analysis, "groups.md")) as f:
            md = f.read()
        self.assertIn("| clump | dense | 0.3 |", md)
        self.assertIn("| hexagon | loose | 0.3 |", md)

    def test_second_campaign_run_skips_both(self):
        again = run(sys.executable, os.path.join(SOURCE, "tools", "campaign"), CAMPAIGN,
                    "--out", self.out, "--granula", BINARY, "--jobs", "1")
        self.assertIn("2 done, 0 to run", again)


if __name__ == "__main__":
    unittest.main()
