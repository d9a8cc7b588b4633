"""samples.csv (one row per sample), groups.csv and groups.md (mean and standard deviation over
the seeds of each (shape, alpha, state))."""
import csv
import math

import numpy as np

KEYS = ("shape", "alpha", "state")
TEXT = ("tag", "shape", "state")
# Not averaged over seeds: identifiers.
NOT_AVERAGED = ("tag", "shape", "alpha", "state", "seed", "N")

# The columns of groups.md: (column, heading, scale). Fractions are shown in %.
MD_COLUMNS = [
    ("xi_i", "xi_i", 1), ("z_i", "z*_i", 1), ("zg_i", "zg_i", 1),
    ("eps_p", "eps_p %", 100), ("phi_p", "phi_p deg", 1), ("phi_t", "phi_t deg", 1),
    ("eta_t_slope", "d eta/d eps1 (t)", 1),
    ("psi_p", "psi_p deg", 1), ("psi_t", "psi_t deg", 1),
    ("CEpct_i", "CE% i", 1), ("CEpct_p", "CE% p", 1), ("CEpct_c", "CE% c", 1),
    ("frac_SC_c", "SC% c", 100), ("frac_CC_c", "CC% c", 100),
    ("omega_ip", "omega* i-p", 1), ("lambda_SC_ip", "lambda SC i-p", 1),
    ("lambda_CC_ip", "lambda CC i-p", 1), ("omega_pc", "omega* p-c", 1),
    ("lambda_SC_pc", "lambda SC p-c", 1), ("lambda_CC_pc", "lambda CC p-c", 1),
    ("P_all_ip", "<P> all i-p", 1), ("P_all_pc", "<P> all p-c", 1),
    ("s2_max", "S2 max", 1), ("s2_end", "S2 end", 1), ("s2full_end", "S2full end", 1),
]


def columns_of(rows):
    """The union of the rows' keys, in first-seen order."""
    cols = []
    for r in rows:
        for k in r:
            if k not in cols:
                cols.append(k)
    return cols


def write_csv(path, rows, cols=None):
    cols = cols or columns_of(rows)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in rows:
            w.writerow([fmt(r.get(c, "")) for c in cols])
    return path


def fmt(v):
    if isinstance(v, float):
        return f"{v:.8g}"
    return v


def group_rows(rows):
    """Group the sample rows by (shape, alpha, state) -> list of group dicts.

    Each group: shape, alpha, state, n_seeds, seeds, then X_mean and X_std for every numeric
    column X. X_std is the sample standard deviation over seeds (ddof = 1); with one seed it is 0
    (no spread measured; n_seeds says so). nan values (e.g. an undefined ratio) are left out.
    """
    groups = {}
    for r in rows:
        groups.setdefault(tuple(r[k] for k in KEYS), []).append(r)
    cols = [c for c in columns_of(rows) if c not in NOT_AVERAGED]
    out = []
    for key in sorted(groups, key=lambda k: (k[0], k[2], k[1])):
        members = groups[key]
        g = dict(zip(KEYS, key))
        g["n_seeds"] = len(members)
        g["seeds"] = " ".join(str(m["seed"]) for m in members)
        for c in cols:
            vals = np.array([float(m[c]) for m in members if isinstance(m.get(c), (int, float))],
                            dtype=float)
            vals = vals[np.isfinite(vals)]
            if len(vals) == 0:
                g[c + "_mean"], g[c + "_std"] = float("nan"), float("nan")
                continue
            g[c + "_mean"] = float(vals.mean())
            g[c + "_std"] = float(vals.std(ddof=1)) if len(vals) > 1 else 0.0
        out.append(g)
    return out


def write_md(path, groups, params):
    """groups.md: one line per group, mean +- std of the main observables."""
    lines = ["# Study observables per (shape, alpha, state): mean +- standard deviation over seeds",
             "",
             f"States: i isotropic (row 0), p the peak of eta smoothed by a centred running mean of "
             f"{params['smooth_rows']} rows, c the end of the test. phi_t = asin(mean eta) over "
             f"eps1 in [eps1_end - {100 * params['threshold_window']:g}%, eps1_end], with the "
             f"slope d eta/d eps1 of a line fit there. psi > 0 = dilation "
             f"(sin psi = -d eps_v / d(eps1 - eps3), fits against eps1): psi_p over "
             f"[eps_p - {100 * params['peak_half_window']:g}%, eps_p + "
             f"{100 * params['peak_half_window']:g}%] (clipped), psi_t over the phi_t window. "
             "CE% = CE group (clumps) or polygon CE over N*. lambda = N_b / (omega* N_a) ("
             "doc/model/observables.md), <P> = sum N_b(theta) / sum N_a(theta).",
             ""]
    head = ["shape", "state", "alpha", "n"] + [h for _, h, _ in MD_COLUMNS]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "---|" * len(head))
    for g in groups:
        cells = [g["shape"], g["state"], f"{g['alpha']:g}", str(g["n_seeds"])]
        for col, _, scale in MD_COLUMNS:
            m, s = g.get(col + "_mean", float("nan")), g.get(col + "_std", float("nan"))
            if not (isinstance(m, float) and math.isfinite(m)):
                cells.append("-")
            elif g["n_seeds"] > 1:
                cells.append(f"{m * scale:.4g} ± {s * scale:.2g}")
            else:
                cells.append(f"{m * scale:.4g}")
        lines.append("| " + " | ".join(cells) + " |")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path
