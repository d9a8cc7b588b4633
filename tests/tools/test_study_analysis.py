"""Unit tests of tools/study: the readers on hand-written LAMMPS ave/time files and every
observable on synthetic data with a known answer.

    /usr/bin/python3 -m unittest tests/tools/test_study_analysis.py   (from the source dir)
"""
import math
import os
import sys
import tempfile
import unittest

import numpy as np

SOURCE = os.environ.get("GRANULA_SOURCE_DIR",
                        os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(SOURCE, "tools"))

from study import observables as ob  # noqa: E402
from study import readers, tables  # noqa: E402

SCALAR = """# Time-averaged data for fix series
# TimeStep v_t v_eps1 v_eta c_ct[1]
0 0.5 0 0.00122895 149
337 0.502 2.49341e-05 0.0124549 148

1000 0.51 1e-3 -0.25 7
"""

VECTOR = """# Time-averaged data for fix orient
# TimeStep Number-of-rows
# Row c_fab
0 10
1 4
2 6
3 9
4 9
5 6
6 1
7 2
8 3
9 4
10 5
500 10
1 1
2 2
3 3
4 4
5 5
6 0
7 0
8 0
9 0
10 1.5
"""


def write(path, text):
    with open(path, "w") as f:
        f.write(text)
    return path


class Readers(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.dir.cleanup()

    def test_scalar_file(self):
        names, data = readers.read_scalar(write(os.path.join(self.dir.name, "s.txt"), SCALAR))
        self.assertEqual(names, ["TimeStep", "v_t", "v_eps1", "v_eta", "c_ct[1]"])
        self.assertEqual(data.shape, (3, 5))
        self.assertEqual(data[1, 2], 2.49341e-05)
        self.assertEqual(data[2, 3], -0.25)
        s = readers.Series(os.path.join(self.dir.name, "s.txt"))
        np.testing.assert_array_equal(s.steps, [0, 337, 1000])
        np.testing.assert_array_equal(s["c_ct[1]"], [149, 148, 7])
        with self.assertRaises(KeyError):
            s["v_sig1"]

    def test_vector_file(self):
        path = write(os.path.join(self.dir.name, "o.txt"), VECTOR)
        steps, blocks, names = readers.read_vector(path)
        np.testing.assert_array_equal(steps, [0, 500])
        self.assertEqual(names, ["Row", "c_fab"])
        np.testing.assert_array_equal(blocks[0], [4, 6, 9, 9, 6, 1, 2, 3, 4, 5])
        np.testing.assert_array_equal(blocks[1], [1, 2, 3, 4, 5, 0, 0, 0, 0, 1.5])
        o = readers.Orientation(path)
        self.assertEqual(o.bins, 2)  # 10 rows = 5 classes x 2 bins
        np.testing.assert_array_equal(o.hist("all", 0), [4, 6])
        np.testing.assert_array_equal(o.hist("EE", 0), [6, 1])
        np.testing.assert_array_equal(o.hist("CC", 1), [0, 1.5])
        np.testing.assert_array_equal(o.theta_centres(), [45.0, 135.0])

    def test_partial_last_block_is_ignored(self):
        path = write(os.path.join(self.dir.name, "o.txt"), VECTOR + "900 10\n1 3\n2 3\n")
        steps, blocks, _ = readers.read_vector(path)
        np.testing.assert_array_equal(steps, [0, 500])

    def test_tag(self):
        self.assertEqual(readers.parse_tag("hexagon_0.134_loose_2_N500"),
                         dict(shape="hexagon", alpha=0.134, state="loose", seed=2, n=500))
        self.assertIsNone(readers.parse_tag("analysis"))


class Peak(unittest.TestCase):
    def test_running_mean(self):
        y = np.array([0.0, 1.0, 2.0, 3.0, 10.0, 5.0])
        # h = 0, 1, 2, 2, 1, 0 rows either side
        np.testing.assert_allclose(ob.running_mean(y, 5),
                                   [0.0, 1.0, 16 / 5, 21 / 5, 6.0, 5.0])
        np.testing.assert_array_equal(ob.running_mean(y, 1), y)

    def test_gaussian_peak(self):
        e = np.linspace(0.0, 0.1, 501)
        eta = 0.2 + 0.4 * np.exp(-((e - 0.03) ** 2) / 1e-4)
        eps_p, eta_p, phi_p, k = ob.peak(e, eta)
        self.assertAlmostEqual(eps_p, 0.03, places=12)
        # the centred mean of 5 rows (0.02% apart) at the top, a little below the raw 0.6
        top = 0.2 + 0.4 * np.mean(np.exp(-((np.arange(-2, 3) * 2e-4) ** 2) / 1e-4))
        self.assertAlmostEqual(eta_p, top, places=12)
        self.assertAlmostEqual(eta_p, 0.6, delta=5e-4)
        self.assertAlmostEqual(phi_p, math.degrees(math.asin(top)), places=10)

    def test_smoothing_ignores_one_noisy_row(self):
        e = np.linspace(0.0, 0.1, 501)
        eta = 0.2 + 0.4 * np.exp(-((e - 0.03) ** 2) / 1e-4)
        eta[400] = 0.9  # a single spike of the servo
        eps_p, eta_p, _, _ = ob.peak(e, eta, rows=5)
        self.assertAlmostEqual(eps_p, 0.03, places=12)
        eps_raw, _, _, _ = ob.peak(e, eta, rows=1)
        self.assertAlmostEqual(eps_raw, e[400])


class Threshold(unittest.TestCase):
    def test_plateau(self):
        e = np.linspace(0.0, 0.15, 601)
        eta = np.where(e < 0.1, 0.6 - 1.0 * (e - 0.03), 0.5)
        phi_t, eta_t, slope, lo, hi = ob.threshold(e, eta, 0.02)
        self.assertAlmostEqual(eta_t, 0.5, places=12)
        self.assertAlmostEqual(phi_t, 30.0, places=9)
        self.assertAlmostEqual(slope, 0.0, places=9)
        self.assertAlmostEqual(lo, 0.13)
        self.assertAlmostEqual(hi, 0.15)

    def test_slope_seen(self):
        e = np.linspace(0.0, 0.15, 601)
        eta = 0.3 + 2.0 * e
        _, eta_t, slope, _, _ = ob.threshold(e, eta, 0.02)
        self.assertAlmostEqual(slope, 2.0, places=9)
        self.assertAlmostEqual(eta_t, 0.3 + 2.0 * 0.14, places=9)


class Dilatancy(unittest.TestCase):
    def test_dilating_is_positive(self):
        e1 = np.linspace(0.0, 0.05, 201)
        a = 0.5  # eps_v = -a eps1: dilation (compression-positive strains)
        e3 = -a * e1 - e1
        psi, lo, hi = ob.dilatancy(e1, e3, 0.01, 0.03)
        # sin psi = -d eps_v / d(eps1 - eps3) = a / (2 + a)
        self.assertAlmostEqual(psi, math.degrees(math.asin(a / (2 + a))), places=9)
        self.assertAlmostEqual(lo, 0.01)
        self.assertAlmostEqual(hi, 0.03)

    def test_contracting_is_negative(self):
        e1 = np.linspace(0.0, 0.05, 201)
        e3 = -0.2 * e1  # eps_v = 0.8 eps1: contraction
        psi, _, _ = ob.dilatancy(e1, e3, 0.0, 0.05)
        self.assertAlmostEqual(psi, -math.degrees(math.asin(0.8 / 1.2)), places=9)

    def test_window_is_used(self):
        e1 = np.linspace(0.0, 0.05, 201)
        e3 = np.where(e1 < 0.02, -0.2 * e1, -0.2 * 0.02 - 1.5 * (e1 - 0.02))
        psi, _, _ = ob.dilatancy(e1, e3, 0.03, 0.05)
        self.assertAlmostEqual(psi, math.degrees(math.asin(0.5 / 2.5)), places=9)


class Contacts(unittest.TestCase):
    def test_omega_lambda(self):
        om, lam = ob.omega_lambda(100, 80, 60, 56)
        self.assertAlmostEqual(om, 0.8, places=14)
        self.assertAlmostEqual(lam, 56 / (0.8 * 60), places=14)  # N_b / (omega* N_a)
        # lambda = 1 when the group keeps its share of N*
        self.assertAlmostEqual(ob.omega_lambda(100, 80, 40, 32)[1], 1.0, places=14)
        # ten complex contacts become simple ones, N* unchanged: SC gains (> 1), CC loses (< 1)
        self.assertAlmostEqual(ob.omega_lambda(100, 100, 60, 70)[1], 70 / 60, places=14)
        self.assertAlmostEqual(ob.omega_lambda(100, 100, 40, 30)[1], 30 / 40, places=14)
        self.assertTrue(math.isnan(ob.omega_lambda(100, 80, 0, 5)[1]))

    def test_orientation_ratio(self):
        p, pm, pa = ob.orientation_ratio([10, 20, 0, 40], [5, 30, 3, 40])
        np.testing.assert_allclose(p[[0, 1, 3]], [0.5, 1.5, 1.0])
        self.assertTrue(np.isnan(p[2]))
        self.assertAlmostEqual(pm, 78 / 70, places=14)
        self.assertAlmostEqual(pa, 1.0, places=14)

    def test_s2_summary(self):
        e = np.linspace(0, 0.1, 11)
        s2 = np.array([0, 0.3, 0.6, 0.8, 0.7, 0.65, 0.6, 0.6, 0.6, 0.6, 0.55])
        self.assertEqual(ob.s2_summary(e, s2), (0.8, e[3], 0.55))


def synthetic_sample(folder, n=401, end=0.1):
    """A sample folder with known answers; columns shuffled and a user column added, so that
    reading by name (not by position) is exercised."""
    e1 = np.linspace(0.0, end, n)
    eta = np.where(e1 < 0.08, 0.25 + 0.4 * np.exp(-((e1 - 0.03) ** 2) / 2e-4), 0.25)
    eta = np.where(e1 >= 0.08, 0.25, eta)
    e3 = -1.5 * e1  # eps_v = -0.5 eps1 everywhere: sin psi = 0.5 / 2.5
    steps = np.arange(n) * 100
    ct = np.zeros((n, 22))
    k_p = int(np.argmin(np.abs(e1 - 0.03)))
    nstar = np.where(np.arange(n) == 0, 200.0, np.where(np.arange(n) < k_p, 180.0, 160.0))
    nstar[k_p] = 170.0
    sc = np.where(np.arange(n) == 0, 100.0, 110.0)
    sc[k_p] = 119.0
    cc = nstar - sc
    ct[:, 0] = nstar
    ct[:, 1] = sc + 2 * cc
    ct[:, 8] = 0.9 * nstar  # CE group
    ct[:, 9] = 0.1 * nstar
    ct[:, 10] = sc
    ct[:, 11] = cc
    ct[:, 18] = 0.9
    ct[:, 19] = 0.1
    ct[:, 20] = sc / nstar
    ct[:, 21] = cc / nstar
    cols = {"v_t": steps * 1e-3, "v_eps1": e1, "v_eps3": e3, "v_epsv": e1 + e3,
            "v_sig1": 1e4 * (1 + eta) / (1 - eta), "v_sig3": np.full(n, 1e4), "v_eta": eta,
            "c_xi": np.full(n, 0.84), "c_z": np.full(n, 4.1), "c_zg": np.full(n, 3.9),
            "c_s2": np.minimum(e1 * 20, 0.7), "c_s2full": np.minimum(e1 * 10, 0.6),
            "v_user": np.full(n, 42.0)}
    for k in range(22):
        cols[f"c_ct[{k + 1}]"] = ct[:, k]
    names = list(cols)[::-1]  # reversed: positions differ from the campaign's order
    with open(os.path.join(folder, "series.txt"), "w") as f:
        f.write("# Time-averaged data for fix series\n# TimeStep " + " ".join(names) + "\n")
        for r in range(n):
            f.write(f"{steps[r]} " + " ".join(f"{cols[c][r]:.17g}" for c in names) + "\n")
    bins = 4
    blocks = {0: 0, 1: k_p, 2: n - 1}
    base = np.array([10.0, 20.0, 30.0, 40.0])
    factor = {0: 1.0, 1: 0.5, 2: 0.25}
    with open(os.path.join(folder, "orientation.txt"), "w") as f:
        f.write("# Time-averaged data for fix orient\n# TimeStep Number-of-rows\n# Row c_fab\n")
        for b, r in blocks.items():
            f.write(f"{steps[r]} {5 * bins}\n")
            vals = np.concatenate([base * factor[b] * (c + 1) for c in range(5)])
            for k, v in enumerate(vals):
                f.write(f"{k + 1} {v:g}\n")
    with open(os.path.join(folder, "done"), "w") as f:
        f.write(f"eps1_end {end} steps {steps[-1]} rec_every 100 snap_every 1000 edot_dt 1e-7\n")
    return e1, k_p


class Sample(unittest.TestCase):
    def test_analyze_synthetic_sample(self):
        with tempfile.TemporaryDirectory() as top:
            folder = os.path.join(top, "clump_0.2_dense_3_N80")
            os.mkdir(folder)
            e1, k_p = synthetic_sample(folder)
            row, ex = ob.analyze_sample(folder)
            self.assertEqual((row["shape"], row["alpha"], row["state"], row["seed"]),
                             ("clump", 0.2, "dense", 3))
            self.assertAlmostEqual(row["xi_i"], 0.84)
            self.assertAlmostEqual(row["z_i"], 4.1)
            self.assertAlmostEqual(row["eps_p"], e1[k_p], places=12)
            self.assertAlmostEqual(row["eta_p"], 0.65, delta=1e-3)
            self.assertAlmostEqual(row["phi_t"], math.degrees(math.asin(0.25)), places=9)
            self.assertAlmostEqual(row["eta_t_slope"], 0.0, places=9)
            psi = math.degrees(math.asin(0.2))
            self.assertAlmostEqual(row["psi_p"], psi, places=9)
            self.assertAlmostEqual(row["psi_t"], psi, places=9)
            self.assertAlmostEqual(row["psi_p_lo"], 0.02, places=9)
            self.assertAlmostEqual(row["psi_p_hi"], 0.04, places=9)
            self.assertAlmostEqual(row["omega_ip"], 170 / 200, places=12)
            self.assertAlmostEqual(row["lambda_SC_ip"], 119 / ((170 / 200) * 100), places=12)
            self.assertAlmostEqual(row["lambda_CC_ip"], 51 / ((170 / 200) * 100), places=12)
            self.assertAlmostEqual(row["omega_pc"], 160 / 170, places=12)
            self.assertAlmostEqual(row["lambda_SC_pc"], 110 / ((160 / 170) * 119), places=12)
            self.assertAlmostEqual(row["CEpct_c"], 90.0, places=9)
            self.assertAlmostEqual(row["P_all_ip"], 0.5, places=12)
            self.assertAlmostEqual(row["P_CC_pc"], 0.5, places=12)
            self.assertEqual(row["block_eps_dist_p"], 0.0)
            self.assertAlmostEqual(row["s2_max"], 0.7)
            self.assertAlmostEqual(row["s2full_end"], 0.6)
            groups = tables.group_rows([row, dict(row, seed=4, phi_t=row["phi_t"] + 2.0)])
            self.assertEqual(len(groups), 1)
            self.assertEqual(groups[0]["n_seeds"], 2)
            self.assertAlmostEqual(groups[0]["phi_t_mean"], row["phi_t"] + 1.0, places=9)
            self.assertAlmostEqual(groups[0]["phi_t_std"], math.sqrt(2.0), places=9)

    def test_incomplete_sample_is_skipped(self):
        with tempfile.TemporaryDirectory() as top:
            for name in ("clump_0.2_dense_1_N80", "clump_0.2_dense_2_N80"):
                os.mkdir(os.path.join(top, name))
                synthetic_sample(os.path.join(top, name), n=50)
            os.remove(os.path.join(top, "clump_0.2_dense_2_N80", "done"))
            complete, incomplete = readers.find_samples([top])
            self.assertEqual([os.path.basename(p) for p in complete], ["clump_0.2_dense_1_N80"])
            self.assertEqual([os.path.basename(p) for p in incomplete], ["clump_0.2_dense_2_N80"])


if __name__ == "__main__":
    unittest.main()
