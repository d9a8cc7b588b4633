"""The per-sample observables of the study, each a plain function of numpy arrays.

Conventions of the inputs (series.txt): engineering strains, compression positive; so
eps_v = eps1 + eps3 > 0 is a contraction and eps_v < 0 a dilation. eta = (sig1 - sig3) /
(sig1 + sig3) = sin(phi) of the mobilised friction angle.

States of the paper: eps_i the isotropic state (row 0, eps1 = 0), eps_p the stress peak (maximum
of the smoothed eta), eps_c the end of the test (the last row: the paper's "critical state").
"""
import math

import numpy as np

from . import readers

# Defaults of the windows (fractions of strain, not %); every one is a parameter of the functions
# and is written into samples.csv / groups.md.
SMOOTH_ROWS = 5          # centred running mean over 5 rows for the peak of eta
THRESHOLD_WINDOW = 0.02  # phi_t: mean eta over eps1 in [eps1_end - 2%, eps1_end]
PEAK_HALF_WINDOW = 0.01  # psi_p: fit over eps1 in [eps_p - 1%, eps_p + 1%], clipped to the test

# c_ct indices of compute contacts (counts 1..12, fractions over N* 13..22 of counts 3..12).
CT = {"Nstar": 1, "points": 2, "i": 3, "ii": 4, "iii": 5, "iv": 6, "polyCE": 7, "polyEE": 8,
      "CE": 9, "EE": 10, "SC": 11, "CC": 12}
FRACTION_OF = {name: k + 10 for name, k in CT.items() if 3 <= k <= 12}


def running_mean(y, rows=SMOOTH_ROWS):
    """Centred running mean over `rows` rows (odd; the window shrinks, still centred, at the ends).

    The value at k is the mean of y[k-h .. k+h] with h = min(rows // 2, k, n-1-k), so the first and
    last rows keep their own value and no end is biased towards its neighbours on one side.
    """
    y = np.asarray(y, dtype=float)
    n = len(y)
    half = max(int(rows) // 2, 0)
    out = np.empty(n)
    csum = np.concatenate([[0.0], np.cumsum(y)])
    for k in range(n):
        h = min(half, k, n - 1 - k)
        out[k] = (csum[k + h + 1] - csum[k - h]) / (2 * h + 1)
    return out


def peak(eps1, eta, rows=SMOOTH_ROWS):
    """The stress peak: (eps_p, eta_p, phi_p [deg], index).

    eta_p is the maximum of eta smoothed by `running_mean(eta, rows)` (robust to the noise of the
    lateral servo, which would otherwise pick a single noisy row); eps_p is eps1 at that row;
    phi_p = asin(eta_p) in degrees. rows = 1 takes the raw maximum.
    """
    smooth = running_mean(eta, rows)
    k = int(np.argmax(smooth))
    eta_p = float(smooth[k])
    return float(eps1[k]), eta_p, math.degrees(math.asin(min(max(eta_p, -1.0), 1.0))), k


def window_mask(eps1, lo, hi):
    """Rows with lo <= eps1 <= hi; at least the two rows nearest the window if it holds fewer."""
    eps1 = np.asarray(eps1, dtype=float)
    mask = (eps1 >= lo) & (eps1 <= hi)
    if mask.sum() < 2:
        centre = 0.5 * (lo + hi)
        nearest = np.argsort(np.abs(eps1 - centre))[:2]
        mask = np.zeros(len(eps1), dtype=bool)
        mask[nearest] = True
    return mask


def threshold(eps1, eta, window=THRESHOLD_WINDOW):
    """The large-strain threshold: (phi_t [deg], eta_t, slope, lo, hi).

    eta_t = mean of eta over eps1 in [eps1_end - window, eps1_end] (clipped at 0: a test shorter
    than the window uses all of it); phi_t = asin(eta_t). slope = d eta / d eps1 of a least-squares
    line over the same rows: near 0 on a plateau (|slope| * window small against eta_t).
    """
    eps1 = np.asarray(eps1, dtype=float)
    eta = np.asarray(eta, dtype=float)
    hi = float(eps1[-1])
    lo = max(hi - window, float(eps1[0]))
    m = window_mask(eps1, lo, hi)
    eta_t = float(eta[m].mean())
    slope = float(np.polyfit(eps1[m], eta[m], 1)[0])
    return math.degrees(math.asin(min(max(eta_t, -1.0), 1.0))), eta_t, slope, lo, hi


def dilatancy(eps1, eps3, lo, hi):
    """Dilatancy angle psi [deg] over eps1 in [lo, hi], positive for a dilating sample.

    The paper writes sin psi = (d eps1 + d eps3) / (d eps1 - d eps3). That ratio is unchanged if
    every strain changes sign, so the choice of compression- or extension-positive strains does
    not fix its sign: a dilating sample (|d eps3| > d eps1 in a biaxial test) makes it negative
    in both. The study (as soil mechanics) reports dilatancy as positive, so here
        sin psi = -(d eps1 + d eps3) / (d eps1 - d eps3) = -d eps_v / (d eps1 - d eps3),
    with eps_v = eps1 + eps3 compression-positive: psi > 0 dilation, psi < 0 contraction.
    d eps_v and d(eps1 - eps3) are the slopes against eps1 of least-squares lines over the window
    (a linear fit, not the ratio of two end differences, so noise of single rows averages out).
    Returns (psi, lo, hi) with the window actually used.
    """
    eps1 = np.asarray(eps1, dtype=float)
    eps3 = np.asarray(eps3, dtype=float)
    m = window_mask(eps1, lo, hi)
    dv = np.polyfit(eps1[m], eps1[m] + eps3[m], 1)[0]
    dd = np.polyfit(eps1[m], eps1[m] - eps3[m], 1)[0]
    s = -dv / dd
    return math.degrees(math.asin(min(max(s, -1.0), 1.0))), float(eps1[m].min()), float(eps1[m].max())


def omega_lambda(nstar_a, nstar_b, n_a, n_b):
    """omega* = N*_b / N*_a and lambda = N_b / (omega* N_a) for one contact group (SC or CC).

    N* counts neighbour contacts (a pair of grains once); N is the count of the group at states
    a and b. lambda = (N_b / N*_b) / (N_a / N*_a), the group's share of N* at b over that at a:
    lambda > 1 when the group gains on the others. The paper (sec. 5.1) prints
    lambda = omega* N_a / N_b, the inverse; its own reading ("lambda smaller than 1 for CC and
    greater than 1 for SC ... a transformation of CC into SC") holds only for this one, so this
    is the one computed (doc/model/observables.md). Returns nan where a divisor is 0.
    """
    omega = nstar_b / nstar_a if nstar_a else float("nan")
    lam = n_b / (omega * n_a) if (n_a and omega) else float("nan")
    return float(omega), float(lam)


def orientation_ratio(n_a, n_b):
    """P(theta) = N_b(theta) / N_a(theta) per bin (nan where N_a = 0), and <P>.

    <P> = sum_theta N_b / sum_theta N_a: the paper reads <P> as "a global evaluation of the
    proportion of gained or lost contacts", i.e. (contacts at b) / (contacts at a). That is P
    integrated over theta with the weight N_a(theta) (sum N_a P / sum N_a); the plain angle-average
    of P would count a bin of 2 contacts as much as one of 200. The angle-average is also returned
    (over bins with N_a > 0) as P_angle_mean.
    Returns (P array, P_mean, P_angle_mean).
    """
    n_a = np.asarray(n_a, dtype=float)
    n_b = np.asarray(n_b, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        p = np.where(n_a > 0, n_b / np.where(n_a > 0, n_a, 1.0), np.nan)
    total = n_a.sum()
    p_mean = float(n_b.sum() / total) if total > 0 else float("nan")
    finite = np.isfinite(p)
    p_angle = float(p[finite].mean()) if finite.any() else float("nan")
    return p, p_mean, p_angle


def s2_summary(eps1, s2):
    """(S2 max, eps1 at the max, S2 at the end). Row 0 (the reference, S2 = 0) is included."""
    s2 = np.asarray(s2, dtype=float)
    k = int(np.nanargmax(s2))
    return float(s2[k]), float(eps1[k]), float(s2[-1])


def contacts_at(series, row):
    """Contact census at one series row: N* and the fractions (over N*) of every class.

    Keys: Nstar, SC, CC (counts) and frac_<class> for i, ii, iii, iv (clump classes), CE, EE
    (clump groups: CE = (i)+(ii), EE = (iii)+(iv)), polyCE, polyEE (polygon), SC, CC.
    """
    out = {"Nstar": float(series[f"c_ct[{CT['Nstar']}]"][row]),
           "SC": float(series[f"c_ct[{CT['SC']}]"][row]),
           "CC": float(series[f"c_ct[{CT['CC']}]"][row])}
    for name, k in FRACTION_OF.items():
        out["frac_" + name] = float(series[f"c_ct[{k}]"][row])
    return out


def nearest_block(block_steps, series, eps):
    """Index of the orientation block whose eps1 (that of the series row of the same step) is
    nearest eps, and |eps1_block - eps|."""
    steps = series.steps
    eps1 = series["v_eps1"]
    row_of = {int(s): k for k, s in enumerate(steps)}
    block_eps = np.array([eps1[row_of[int(s)]] if int(s) in row_of else np.nan for s in block_steps])
    k = int(np.nanargmin(np.abs(block_eps - eps)))
    return k, float(abs(block_eps[k] - eps)), block_eps


def analyze_sample(path, threshold_window=THRESHOLD_WINDOW, peak_half_window=PEAK_HALF_WINDOW,
                   smooth_rows=SMOOTH_ROWS):
    """Every observable of one complete sample folder -> (row dict for samples.csv, extras).

    extras holds what the figures need: the curves and the orientation histograms at eps_i,
    eps_p, eps_c.
    """
    import os
    tag = readers.parse_tag(os.path.basename(os.path.normpath(path))) or {}
    s = readers.Series(os.path.join(path, "series.txt"))
    eps1, eps3, epsv, eta = s["v_eps1"], s["v_eps3"], s["v_epsv"], s["v_eta"]
    row = dict(tag=os.path.basename(os.path.normpath(path)), shape=tag.get("shape", "?"),
               alpha=tag.get("alpha", float("nan")), state=tag.get("state", "?"),
               seed=tag.get("seed", 0), N=tag.get("n", 0))
    row["rows"] = len(s)
    row["eps1_end"] = float(eps1[-1])
    row["xi_i"] = float(s["c_xi"][0])
    row["z_i"] = float(s["c_z"][0])
    row["zg_i"] = float(s["c_zg"][0])
    row["xi_c"] = float(s["c_xi"][-1])
    row["z_c"] = float(s["c_z"][-1])

    eps_p, eta_p, phi_p, kp = peak(eps1, eta, smooth_rows)
    row.update(eps_p=eps_p, eta_p=eta_p, phi_p=phi_p, smooth_rows=smooth_rows,
               peak_at_end=int(kp >= len(s) - 1 - smooth_rows // 2))
    phi_t, eta_t, slope, tlo, thi = threshold(eps1, eta, threshold_window)
    row.update(phi_t=phi_t, eta_t=eta_t, eta_t_slope=slope, t_window=threshold_window,
               t_lo=tlo, t_hi=thi)
    plo = max(eps_p - peak_half_window, float(eps1[0]))
    phi = min(eps_p + peak_half_window, float(eps1[-1]))
    psi_p, plo, phi = dilatancy(eps1, eps3, plo, phi)
    psi_t, _, _ = dilatancy(eps1, eps3, tlo, thi)
    row.update(psi_p=psi_p, psi_p_lo=plo, psi_p_hi=phi, psi_t=psi_t)

    states = {"i": 0, "p": kp, "c": len(s) - 1}
    census = {k: contacts_at(s, r) for k, r in states.items()}
    for st, c in census.items():
        row[f"eps_{st}"] = float(eps1[states[st]])
        for key, v in c.items():
            row[f"{key}_{st}"] = v
        # The CE % of the paper's corner-edge figure: the CE group for clumps, CE for polygons.
        row[f"CEpct_{st}"] = 100.0 * (c["frac_polyCE"] if row["shape"] == "hexagon" else c["frac_CE"])
    for a, b in (("i", "p"), ("p", "c")):
        for grp in ("SC", "CC"):
            om, lam = omega_lambda(census[a]["Nstar"], census[b]["Nstar"],
                                   census[a][grp], census[b][grp])
            row[f"omega_{a}{b}"] = om
            row[f"lambda_{grp}_{a}{b}"] = lam

    for rule, col in (("s2", "c_s2"), ("s2full", "c_s2full")):
        mx, emx, end = s2_summary(eps1, s[col])
        row.update({f"{rule}_max": mx, f"{rule}_eps_max": emx, f"{rule}_end": end})

    extras = dict(eps1=eps1, eps3=eps3, epsv=epsv, eta=eta, s2=s["c_s2"], s2full=s["c_s2full"],
                  path=path)
    opath = os.path.join(path, "orientation.txt")
    if os.path.exists(opath):
        o = readers.Orientation(opath)
        if len(o.steps):
            blocks = {}
            for st in ("i", "p", "c"):
                k, dist, _ = nearest_block(o.steps, s, row[f"eps_{st}"])
                blocks[st] = k
                row[f"block_eps_dist_{st}"] = dist
            extras["theta"] = o.theta_centres()
            extras["hist"] = {st: {cls: o.hist(cls, k) for cls in readers.ORIENTATION_CLASSES}
                              for st, k in blocks.items()}
            for a, b in (("i", "p"), ("p", "c")):
                for cls in ("all", "SC", "CC"):
                    _, pm, pa = orientation_ratio(extras["hist"][a][cls], extras["hist"][b][cls])
                    row[f"P_{cls}_{a}{b}"] = pm
                    row[f"Pang_{cls}_{a}{b}"] = pa
    done = readers.read_done(os.path.join(path, "done"))
    cost = readers.read_cost(os.path.join(path, "cost.txt"))
    row["steps"] = done.get("steps", float("nan"))
    row["wall_s"] = cost.get("wall_s", float("nan"))
    row["cpu_s"] = cost.get("cpu_s", float("nan"))
    return row, extras
