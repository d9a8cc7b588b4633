#!/usr/bin/python3
"""P(theta) = N_b(theta) / N_a(theta): the ratio of two contact-orientation histograms written by
`compute ID group orientation N file template` (Szarf et al. 2011, sec. 5.2).

    tools/orientation_ratio.py orient.1000.txt orient.50000.txt [--column all|CE|EE|SC|CC]
                               [--out ratio.txt] [--plot ratio.png] [--title TEXT]

Prints (or writes with --out) one line per bin: bin, theta_lo, theta_hi [deg], N_a, N_b, P
(nan where N_a = 0). --plot draws P(theta) as a polar curve over the full turn (a direction and
its opposite are the same contact direction, so [180, 360) mirrors [0, 180)) with the circle
P = 1 for reference. Both files must have the same bins.
"""
import argparse
import sys

import numpy as np

COLUMNS = ["all", "CE", "EE", "SC", "CC"]


def read_histogram(path):
    header = None
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("# bin"):
                header = line[1:].split()
            elif line.startswith("#") or not line.strip():
                continue
            else:
                rows.append([float(w) for w in line.split()])
    if header is None or not rows:
        sys.exit(f"{path}: not a histogram of compute orientation (no '# bin ...' header or rows)")
    return header, np.array(rows)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("state_a", help="histogram of the reference state a")
    p.add_argument("state_b", help="histogram of the state b")
    p.add_argument("--column", default="all", choices=COLUMNS, help="contact group (default all)")
    p.add_argument("--out", help="write the ratio table here instead of the screen")
    p.add_argument("--plot", help="write a polar plot of P(theta) (png, pdf, svg)")
    p.add_argument("--title", default=None)
    args = p.parse_args()

    header_a, a = read_histogram(args.state_a)
    header_b, b = read_histogram(args.state_b)
    if a.shape != b.shape or not np.allclose(a[:, 1:3], b[:, 1:3]):
        sys.exit(f"{args.state_a} and {args.state_b} do not have the same bins")
    col = header_a.index(args.column)
    na, nb = a[:, col], b[:, col]
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(na > 0, nb / np.where(na > 0, na, 1), np.nan)

    lines = [f"# P(theta) = N_b / N_a, column {args.column}: a = {args.state_a}, b = {args.state_b}",
             "# bin theta_lo theta_hi N_a N_b P"]
    for k in range(len(na)):
        lines.append(f"{int(a[k, 0])} {a[k, 1]:g} {a[k, 2]:g} {na[k]:g} {nb[k]:g} {ratio[k]:.6g}")
    text = "\n".join(lines) + "\n"
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)

    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        centre = np.radians(0.5 * (a[:, 1] + a[:, 2]))
        theta = np.concatenate([centre, centre + np.pi, centre[:1] + 2 * np.pi])
        r = np.concatenate([ratio, ratio, ratio[:1]])
        fig = plt.figure(figsize=(5, 5))
        ax = fig.add_subplot(projection="polar")
        ax.plot(theta, r, "o-", label=f"P(theta), {args.column}")
        circle = np.linspace(0, 2 * np.pi, 200)
        ax.plot(circle, np.ones_like(circle), "k--", lw=0.8, label="P = 1")
        ax.set_title(args.title or f"N_b / N_a ({args.column})")
        ax.legend(loc="lower left", fontsize="small")
        fig.savefig(args.plot, dpi=150, bbox_inches="tight")


if __name__ == "__main__":
    main()
