#!/usr/bin/python3
"""Counts the pairs in contact of a LAMMPS rounded-polygon scene, for the benchmark's contact count.

  count_body_contacts.py VERTS.dump ROUND
VERTS.dump: `write_dump all local` of `compute body/local id 1 2 3` (body id, world x y z of each
vertex, in order). Two bodies touch when their polygons (vertices only, before rounding) are
closer than 2 ROUND, i.e. when their rounded outlines overlap; that is when LAMMPS's
body/rounded/polygon applies a contact force. Prints the pairs in contact and z = 2 pairs / N.
"""
import math
import sys
from collections import defaultdict


def segment_distance(p, a, b):
    abx, aby = b[0] - a[0], b[1] - a[1]
    t = ((p[0] - a[0]) * abx + (p[1] - a[1]) * aby) / (abx * abx + aby * aby)
    t = min(1.0, max(0.0, t))
    return math.hypot(p[0] - a[0] - t * abx, p[1] - a[1] - t * aby)


def inside(p, poly):
    """p strictly inside the convex polygon (either orientation)."""
    sign = 0
    for k in range(len(poly)):
        a, b = poly[k], poly[(k + 1) % len(poly)]
        c = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
        s = 1 if c > 0 else -1
        if sign and s != sign:
            return False
        sign = s
    return True


def distance(pa, pb):
    """Distance between two convex polygons (0 if they intersect)."""
    if inside(pa[0], pb) or inside(pb[0], pa):
        return 0.0
    d = math.inf
    for p, q in ((pa, pb), (pb, pa)):
        for v in p:
            for k in range(len(q)):
                d = min(d, segment_distance(v, q[k], q[(k + 1) % len(q)]))
    return d


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    r = float(sys.argv[2])
    bodies = defaultdict(list)
    section = False
    for line in open(sys.argv[1]):
        if line.startswith("ITEM: ENTRIES"):
            section = True
            continue
        if line.startswith("ITEM:"):
            section = False
            continue
        if section:
            w = line.split()
            bodies[int(w[0])].append((float(w[1]), float(w[2])))
    ids = sorted(bodies)
    centre, reach = {}, {}
    for i in ids:
        v = bodies[i]
        cx = sum(p[0] for p in v) / len(v)
        cy = sum(p[1] for p in v) / len(v)
        centre[i] = (cx, cy)
        reach[i] = max(math.hypot(p[0] - cx, p[1] - cy) for p in v) + r
    cell = 2.0 * max(reach.values())
    grid = defaultdict(list)
    for i in ids:
        grid[(int(centre[i][0] // cell), int(centre[i][1] // cell))].append(i)
    pairs = 0
    for i in ids:
        cx, cy = int(centre[i][0] // cell), int(centre[i][1] // cell)
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for j in grid.get((cx + dx, cy + dy), ()):
                    if j <= i:
                        continue
                    dc = math.hypot(centre[i][0] - centre[j][0], centre[i][1] - centre[j][1])
                    if dc < reach[i] + reach[j] and distance(bodies[i], bodies[j]) < 2 * r:
                        pairs += 1
    print(f"LAMMPS contacts: {pairs} pairs in contact, z = {2 * pairs / len(ids):.3f} "
          f"({len(ids)} bodies)")


if __name__ == "__main__":
    main()
