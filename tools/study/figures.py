"""The figures of the study, from analysed samples [(row, extras)] (observables.analyze_sample).

Every figure is written as PNG and SVG; each function returns the paths it wrote (empty when the
campaign holds nothing to draw) and draws only the families and alphas present.
Error bars / bands: the standard deviation over seeds, where a group has more than one seed.
"""
import os
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import readers  # noqa: E402

FAMILIES = [("clump", "dense"), ("clump", "loose"), ("hexagon", "dense"), ("hexagon", "loose")]
STYLE = {("clump", "dense"): ("C0", "o", "-"), ("clump", "loose"): ("C0", "s", "--"),
         ("hexagon", "dense"): ("C3", "^", "-"), ("hexagon", "loose"): ("C3", "v", "--")}
CMAP = "viridis"


def save(fig, outdir, name):
    os.makedirs(outdir, exist_ok=True)
    paths = []
    for ext in ("png", "svg"):
        p = os.path.join(outdir, f"{name}.{ext}")
        fig.savefig(p, dpi=130, bbox_inches="tight")
        paths.append(p)
    plt.close(fig)
    return paths


def by_group(samples):
    """{(shape, state, alpha): [(row, extras), ...]}"""
    out = {}
    for row, ex in samples:
        out.setdefault((row["shape"], row["state"], row["alpha"]), []).append((row, ex))
    return out


def mean_curve(members, key, points=200):
    """Mean and std over seeds of extras[key] against eps1 on a common grid [0, min eps1_end]."""
    end = min(float(ex["eps1"][-1]) for _, ex in members)
    grid = np.linspace(0.0, end, points)
    ys = np.array([np.interp(grid, ex["eps1"], ex[key]) for _, ex in members])
    return grid, ys.mean(axis=0), (ys.std(axis=0, ddof=1) if len(ys) > 1 else None)


def family_curves(samples, outdir, key, ylabel, name, scale=1.0):
    """One panel per family present: key against eps1, one curve per alpha (mean over seeds,
    band = std), alpha as colour with a colour bar."""
    groups = by_group(samples)
    present = [f for f in FAMILIES if any(k[:2] == f for k in groups)]
    if not present:
        return []
    alphas = sorted({k[2] for k in groups})
    # The study's range of alpha (0 to 0.5), so that a colour means the same alpha in every figure.
    norm = matplotlib.colors.Normalize(vmin=min(0.0, min(alphas)), vmax=max(0.5, max(alphas)))
    cmap = plt.get_cmap(CMAP)
    # two columns at most (clumps | hexagons), so that the panels keep room for their labels
    ncol = min(2, len(present))
    nrow = (len(present) + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(5.2 * ncol + 1.2, 3.9 * nrow), squeeze=False,
                             layout="constrained")
    flat = axes.ravel()
    for ax in flat[len(present):]:
        ax.set_visible(False)
    for ax, fam in zip(flat, present):
        for key3 in sorted(k for k in groups if k[:2] == fam):
            members = groups[key3]
            grid, m, s = mean_curve(members, key)
            c = cmap(norm(key3[2]))
            ax.plot(100 * grid, scale * m, color=c, lw=1.5, label=f"α={key3[2]:g} (n={len(members)})")
            if s is not None:
                ax.fill_between(100 * grid, scale * (m - s), scale * (m + s), color=c, alpha=0.2, lw=0)
        ax.set_title(f"{fam[0]} {fam[1]}")
        ax.set_xlabel("ε₁ [%]")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=flat.tolist(), label="α", shrink=0.8)
    return save(fig, outdir, name)


def vs_alpha(groups_rows, outdir, panels, name, only=None):
    """Panels of group means (error bar = std over seeds) against alpha, one series per family.

    panels: [(column, ylabel)]; only: restrict to these families."""
    fams = [f for f in FAMILIES if (only is None or f in only)
            and any((g["shape"], g["state"]) == f for g in groups_rows)]
    if not fams:
        return []
    fig, axes = plt.subplots(1, len(panels), figsize=(4.6 * len(panels), 3.8), squeeze=False)
    for ax, (col, ylabel) in zip(axes[0], panels):
        for fam in fams:
            gs = sorted((g for g in groups_rows if (g["shape"], g["state"]) == fam), key=lambda g: g["alpha"])
            a = np.array([g["alpha"] for g in gs])
            m = np.array([g.get(col + "_mean", np.nan) for g in gs], dtype=float)
            s = np.array([g.get(col + "_std", np.nan) if g["n_seeds"] > 1 else np.nan for g in gs], dtype=float)
            c, mk, ls = STYLE[fam]
            ax.errorbar(a, m, yerr=None if np.all(np.isnan(s)) else s, color=c, marker=mk, ls=ls,
                        capsize=3, label=f"{fam[0]} {fam[1]}")
        ax.set_xlabel("α = (R₁ − R₂)/R₁")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    return save(fig, outdir, name)


def lambda_vs_alpha(groups_rows, outdir):
    """lambda(SC), lambda(CC) against alpha, clumps dense: i -> p and p -> c (the paper's Fig.)."""
    gs = sorted((g for g in groups_rows if (g["shape"], g["state"]) == ("clump", "dense")),
                key=lambda g: g["alpha"])
    if not gs:
        return []
    fig, axes = plt.subplots(1, 2, figsize=(9.5, 3.8))
    for ax, (ab, title) in zip(axes, (("ip", "ε_i → ε_p"), ("pc", "ε_p → ε_c"))):
        a = [g["alpha"] for g in gs]
        for grp, mk in (("SC", "o"), ("CC", "s")):
            col = f"lambda_{grp}_{ab}"
            m = [g[col + "_mean"] for g in gs]
            s = [g[col + "_std"] if g["n_seeds"] > 1 else 0.0 for g in gs]
            ax.errorbar(a, m, yerr=s, marker=mk, capsize=3, label=f"λ({grp})")
        ax.axhline(1.0, color="k", lw=0.8, ls=":")
        ax.set_title(f"clump dense, {title}")
        ax.set_xlabel("α")
        ax.set_ylabel("λ = ω* N_a / N_b [-]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    return save(fig, outdir, "lambda_vs_alpha")


def orientation_polar(samples, outdir, alphas=(0.2, 0.5), notes=None):
    """P(theta) polar plots (all, SC, CC; rows i -> p and p -> c), clump dense, per alpha.

    P(theta) per seed, then mean (error bar = std) over seeds; drawn over the full turn (a
    direction and its opposite are the same) with the circle P = 1. Alphas missing from the
    campaign are skipped (noted); if none of them exists, the clump dense alphas present stand in.
    """
    from .observables import orientation_ratio
    notes = notes if notes is not None else []
    groups = by_group(samples)
    have = sorted(k[2] for k in groups if k[:2] == ("clump", "dense")
                  and all("hist" in ex for _, ex in groups[k]))
    chosen = []
    for a in alphas:
        match = [h for h in have if abs(h - a) < 1e-9]
        if match:
            chosen.append(match[0])
        else:
            notes.append(f"P(theta): no clump dense alpha {a:g} sample; skipped")
    if not chosen and have:
        chosen = have[:2]
        notes.append("P(theta): drawing clump dense alpha " + ", ".join(f"{a:g}" for a in chosen)
                     + " instead")
    paths = []
    for a in chosen:
        members = groups[("clump", "dense", a)]
        fig, axes = plt.subplots(2, 3, figsize=(11, 8.5), subplot_kw={"projection": "polar"})
        fig.subplots_adjust(hspace=0.55, wspace=0.35)
        for r, (sa, sb, title) in enumerate((("i", "p", "ε_i → ε_p"), ("p", "c", "ε_p → ε_c"))):
            for c, cls in enumerate(("all", "SC", "CC")):
                ax = axes[r][c]
                ps, means = [], []
                for _, ex in members:
                    p, pm, _ = orientation_ratio(ex["hist"][sa][cls], ex["hist"][sb][cls])
                    ps.append(p)
                    means.append(pm)
                ps = np.array(ps)
                theta = np.radians(members[0][1]["theta"])
                with warnings.catch_warnings():  # a bin empty in every seed: nan, drawn as a gap
                    warnings.simplefilter("ignore", RuntimeWarning)
                    m = np.nanmean(ps, axis=0)
                    s = np.nanstd(ps, axis=0, ddof=1) if len(ps) > 1 else None
                full_t = np.concatenate([theta, theta + np.pi, theta[:1]])
                full_m = np.concatenate([m, m, m[:1]])
                ax.plot(full_t, full_m, "C0-", lw=1.4, label="P(θ)")
                if s is not None:
                    ax.errorbar(np.concatenate([theta, theta + np.pi]), np.concatenate([m, m]),
                                yerr=np.concatenate([s, s]), fmt="none", ecolor="C0", alpha=0.5)
                circle = np.linspace(0, 2 * np.pi, 181)
                ax.plot(circle, np.ones_like(circle), "k:", lw=0.8, label="P = 1")
                ax.set_title(f"{cls}, {title}\n<P> = {np.mean(means):.3f}", fontsize=9, pad=14)
                ax.set_rlabel_position(135)
                ax.tick_params(labelsize=7)
        axes[0][0].legend(fontsize=7, loc="lower left", bbox_to_anchor=(-0.3, -0.15))
        fig.suptitle(f"P(θ) = N_b(θ)/N_a(θ), clump dense α = {a:g} ({len(members)} seed(s)); "
                     "θ = normal direction, ε₁ vertical (90°)", fontsize=10)
        paths += save(fig, outdir, f"orientation_clump_dense_{a:g}")
    return paths


def s2_curves(samples, outdir, per_family=2):
    """S2 against eps1 for a few samples of each family (up to `per_family` alphas, one seed):
    default rule solid, full triangulation dashed."""
    groups = by_group(samples)
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    drawn = 0
    for fam in FAMILIES:
        keys = sorted(k for k in groups if k[:2] == fam)
        if len(keys) > per_family:
            keys = [keys[0], keys[-1]][:per_family]
        for k, key in enumerate(keys):
            row, ex = groups[key][0]
            c, mk, ls = STYLE[fam]
            shade = 0.55 + 0.45 * (k / max(len(keys) - 1, 1))
            col = tuple(shade * np.array(matplotlib.colors.to_rgb(c)))
            ax.plot(100 * ex["eps1"], ex["s2"], color=col, ls=ls,
                    label=f"{fam[0]} {fam[1]} α={key[2]:g} (seed {row['seed']})")
            ax.plot(100 * ex["eps1"], ex["s2full"], color=col, ls=":", lw=0.8)
            drawn += 1
    if not drawn:
        plt.close(fig)
        return []
    ax.set_xlabel("ε₁ [%]")
    ax.set_ylabel("S₂ [-]")
    ax.set_ylim(0, 1)
    ax.set_title("shear localisation indicator S₂ (dotted: full Delaunay triangulation)", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return save(fig, outdir, "s2_vs_eps1")


def strain_maps(samples, outdir, notes=None):
    """I_d per Delaunay triangle at the end of a sample of each (shape, state) present (the
    largest alpha, the first seed, with vtk/sample_strain files: dense clumps, dense polygons,
    loose clumps, loose polygons), drawn at the grain-centre positions the snapshot stores."""
    notes = notes if notes is not None else []
    picks = []
    for state in ("dense", "loose"):
        for shape in ("clump", "hexagon"):
            cands = [(r, ex) for r, ex in samples if r["state"] == state and r["shape"] == shape]
            cands.sort(key=lambda s: (-s[0]["alpha"], s[0]["seed"]))
            for r, ex in cands:
                path = ex.get("path")
                if path and os.path.isdir(os.path.join(path, "vtk")):
                    try:
                        picks.append((r, readers.read_strain_map(path)))
                        break
                    except (FileNotFoundError, ValueError) as err:
                        notes.append(f"strain map: {r['tag']}: {err}")
            else:
                if cands:
                    notes.append(f"strain map: no {shape} {state} sample with strain snapshots")
    if not picks:
        return []
    ncol = min(2, len(picks))
    nrow = (len(picks) + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(6.2 * ncol, 5 * nrow), squeeze=False,
                             layout="constrained")
    for ax in axes.ravel()[len(picks):]:
        ax.set_visible(False)
    for ax, (r, (xy, tris, idd, step)) in zip(axes.ravel(), picks):
        # the scale stops at the 98th percentile: a few triangles at the walls would otherwise
        # take the whole colour range and hide the bands (the bar's arrow marks the clipped)
        tpc = ax.tripcolor(xy[:, 0], xy[:, 1], tris, facecolors=idd, cmap="inferno",
                           edgecolors="none", vmin=0.0, vmax=float(np.percentile(idd, 98)))
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_title(f"{r['tag']}\nε₁ = {100 * r['eps1_end']:.2f} %  (step {step})", fontsize=9)
        fig.colorbar(tpc, ax=ax, label="I_d = ε_I − ε_II [-]", shrink=0.85, extend="max")
    return save(fig, outdir, "strain_maps")


def all_figures(samples, groups_rows, outdir, notes=None):
    """Every figure of the study that the samples allow -> list of paths written."""
    notes = notes if notes is not None else []
    paths = []
    paths += family_curves(samples, outdir, "eta", "η = (σ₁−σ₃)/(σ₁+σ₃) [-]", "eta_vs_eps1")
    paths += family_curves(samples, outdir, "epsv", "ε_v [%] (> 0: contraction)",
                           "epsv_vs_eps1", scale=100.0)
    paths += vs_alpha(groups_rows, outdir, [("xi_i", "ξ (isotropic) [-]"),
                                            ("z_i", "z* (isotropic) [-]")], "xi_z_vs_alpha")
    paths += vs_alpha(groups_rows, outdir, [("phi_p", "φ_p [deg]"), ("phi_t", "φ_t [deg]")],
                      "friction_vs_alpha")
    paths += vs_alpha(groups_rows, outdir, [("psi_p", "ψ near the peak [deg] (> 0 dilation)"),
                                            ("psi_t", "ψ, last window [deg]")], "psi_vs_alpha")
    paths += vs_alpha(groups_rows, outdir, [("CEpct_c", "CE contacts at ε_c [% of N*]")],
                      "ce_vs_alpha")
    paths += lambda_vs_alpha(groups_rows, outdir)
    paths += orientation_polar(samples, outdir, notes=notes)
    paths += s2_curves(samples, outdir)
    paths += strain_maps(samples, outdir, notes=notes)
    return paths


def plot_sample(row, ex, out_png):
    """One sample: eta, eps_v and S2 against eps1 (three panels), with the peak marked."""
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    e = 100 * ex["eps1"]
    axes[0].plot(e, ex["eta"], lw=1, label="η")
    axes[0].plot(100 * row["eps_p"], row["eta_p"], "ro", label=f"peak φ_p = {row['phi_p']:.1f}°")
    axes[0].axhline(row["eta_t"], color="k", ls=":", lw=0.8, label=f"φ_t = {row['phi_t']:.1f}°")
    axes[0].set_ylabel("η = (σ₁−σ₃)/(σ₁+σ₃) [-]")
    axes[1].plot(e, 100 * ex["epsv"], lw=1)
    axes[1].set_ylabel("ε_v [%] (> 0: contraction)")
    axes[1].set_title(f"ψ_p = {row['psi_p']:.1f}°, ψ_t = {row['psi_t']:.1f}° (> 0 dilation)", fontsize=9)
    axes[2].plot(e, ex["s2"], lw=1, label="S₂ (default rule)")
    axes[2].plot(e, ex["s2full"], lw=1, ls="--", label="S₂ full triangulation")
    axes[2].set_ylabel("S₂ [-]")
    axes[2].set_ylim(0, 1)
    for ax in axes:
        ax.set_xlabel("ε₁ [%]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[2].legend(fontsize=8)
    fig.suptitle(row["tag"])
    outdir, name = os.path.split(os.path.abspath(out_png))
    base = name[:-4] if name.endswith(".png") else name
    return save(fig, outdir, base)
