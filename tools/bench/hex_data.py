#!/usr/bin/python3
"""The benchmark's polygon scene in both codes' formats (tools/bench/prepare_hex_data runs it).

  hex_data.py rescale IN.granula.data OUT.granula.data
      Scales lengths (box, walls, centres, sizes) by 1 / (smallest size) so that Rm = 1 exactly,
      as in the anchor scenes of ../shared/bench-lammps, and drops the velocities (both codes start
      the timed scene from rest). A uniform scale keeps the stresses: a contact force k_n h grows
      like the length, and so does the wall it acts on.

  hex_data.py lammps IN.granula.data OUT.lammps.data ROUND
      Writes the same grains as a LAMMPS `atom_style body rounded/polygon 1 N` data file, for
      `pair_style body/rounded/polygon`: LAMMPS's grains are polygons swept by a disc of radius
      ROUND, so every edge is moved inwards by ROUND (each vertex along its bisector, to the
      intersection of the two moved edge lines): the rounded outline then has exactly Granula's
      edges, and differs only at the corners, cut by ROUND (1/sin(phi/2) - 1) for an interior
      angle phi (0.155 ROUND at the hexagons' 120 degrees). Masses and moments are Granula's
      exact ones (density x area x size^2, density x polar moment x size^4), not those of the
      rounded outline. The vertices are written as LAMMPS wants them, as world-frame offsets from
      the centre (LAMMPS finds the body frame itself), so they carry the orientation. The box is
      the walls' box plus a margin; the walls themselves are `fix wall/body/polygon` in the deck.

  hex_data.py info IN.granula.data
      Prints "xlo xhi ylo yhi m_min" of the scene (the LAMMPS deck's walls and time step).
"""
import math
import sys


def read(path):
    """Granula data file (doc/commands/write_data.md) -> dict with box, walls, shapes, grains."""
    lines = []
    with open(path) as f:
        for raw in f:
            words = raw.split("#")[0].split()
            if words:
                lines.append(words)
    box = {}
    walls = "xlo xhi ylo yhi"
    at = 0
    nshapes = ngrains = 0
    while at < len(lines) and lines[at][0] not in ("Shapes", "Grains", "Velocities"):
        w = lines[at]
        if len(w) == 2 and w[1] == "grains":
            ngrains = int(w[0])
        elif len(w) == 2 and w[1] == "shapes":
            nshapes = int(w[0])
        elif w[0] == "walls":
            walls = " ".join(w[1:])
        elif len(w) == 4 and w[2] in ("xlo", "ylo"):
            box[w[2][0]] = (float(w[0]), float(w[1]))
        at += 1
    shapes, grains, velocities = [], [], []
    while at < len(lines):
        section = lines[at][0]
        at += 1
        if section == "Shapes":
            for _ in range(nshapes):
                sid, name, kind, alpha, count = lines[at]
                at += 1
                points = [tuple(float(v) for v in lines[at + k]) for k in range(int(count))]
                at += int(count)
                shapes.append(dict(name=name, kind=kind, alpha=alpha, points=points))
        elif section == "Grains":
            for _ in range(ngrains):
                tag, shape, size, density, x, y, theta, mu = lines[at]
                at += 1
                grains.append(dict(tag=int(tag), shape=int(shape), size=float(size),
                                   density=float(density), x=float(x), y=float(y),
                                   theta=float(theta), mu=float(mu)))
        elif section == "Velocities":
            while at < len(lines) and lines[at][0] not in ("Shapes", "Grains", "Velocities"):
                velocities.append(lines[at])
                at += 1
        else:
            raise SystemExit(f"hex_data.py: {path}: unexpected section '{section}'")
    return dict(box=box, walls=walls, shapes=shapes, grains=grains, velocities=velocities)


def write(path, d):
    g17 = lambda v: repr(float(v))
    with open(path, "w") as f:
        f.write("# Granula data file: the benchmark's polygon scene (tools/bench/hex_data.py)\n\n")
        f.write(f"{len(d['grains'])} grains\n{len(d['shapes'])} shapes\n")
        f.write(f"{g17(d['box']['x'][0])} {g17(d['box']['x'][1])} xlo xhi\n")
        f.write(f"{g17(d['box']['y'][0])} {g17(d['box']['y'][1])} ylo yhi\n")
        f.write(f"walls {d['walls']}\n\nShapes\n\n")
        for k, s in enumerate(d["shapes"]):
            f.write(f"{k + 1} {s['name']} {s['kind']} {s['alpha']} {len(s['points'])}\n")
            for p in s["points"]:
                f.write(" ".join(g17(v) for v in p) + "\n")
        f.write("\nGrains\n\n")
        for g in d["grains"]:
            f.write(f"{g['tag']} {g['shape']} {g17(g['size'])} {g17(g['density'])} {g17(g['x'])} "
                    f"{g17(g['y'])} {g17(g['theta'])} {g17(g['mu'])}\n")


def polygon_moments(points):
    """Area, centroid and polar moment about the centroid (shoelace, doc/model/shapes.md)."""
    a = cx = cy = j = 0.0
    n = len(points)
    for k in range(n):
        (x0, y0), (x1, y1) = points[k], points[(k + 1) % n]
        c = x0 * y1 - x1 * y0
        a += c
        cx += (x0 + x1) * c
        cy += (y0 + y1) * c
        j += c * (x0 * x0 + y0 * y0 + x0 * x1 + y0 * y1 + x1 * x1 + y1 * y1)
    a *= 0.5
    cx /= 6 * a
    cy /= 6 * a
    j = j / 12.0 - a * (cx * cx + cy * cy)
    return a, (cx, cy), j


def shrink(points, r):
    """Moves every edge of a convex CCW polygon inwards by r."""
    n = len(points)
    normals = []
    for k in range(n):
        (x0, y0), (x1, y1) = points[k], points[(k + 1) % n]
        length = math.hypot(x1 - x0, y1 - y0)
        normals.append(((y1 - y0) / length, -(x1 - x0) / length))  # outward for CCW
    out = []
    for k in range(n):
        (ax, ay), (bx, by) = normals[k - 1], normals[k]
        s = r / (1.0 + ax * bx + ay * by)
        out.append((points[k][0] - s * (ax + bx), points[k][1] - s * (ay + by)))
    return out


def rescale(src, dst):
    d = read(src)
    f = 1.0 / min(g["size"] for g in d["grains"])
    d["box"] = {k: (lo * f, hi * f) for k, (lo, hi) in d["box"].items()}
    for g in d["grains"]:
        g["size"] *= f
        g["x"] *= f
        g["y"] *= f
    d["velocities"] = []
    write(dst, d)
    print(f"hex_data.py: {dst}: lengths x {f:.6f} (Rm = 1)")


def lammps(src, dst, r):
    d = read(src)
    shapes = []
    for s in d["shapes"]:
        if s["kind"] != "polygon":
            raise SystemExit(f"hex_data.py: shape '{s['name']}' is not a polygon")
        a, (cx, cy), j = polygon_moments(s["points"])
        pts = [(x - cx, y - cy) for x, y in s["points"]]
        if a < 0:
            raise SystemExit(f"hex_data.py: shape '{s['name']}' is not counter-clockwise")
        shapes.append((pts, a, j))
    nmax = max(len(p) for p, _, _ in shapes)
    (x0, x1), (y0, y1) = d["box"]["x"], d["box"]["y"]
    margin = 0.05 * (x1 - x0)
    with open(dst, "w") as f:
        f.write(f"Granula polygon scene {src} as rounded polygons, rounding radius {r}\n\n")
        f.write(f"{len(d['grains'])} atoms\n{len(d['grains'])} bodies\n1 atom types\n\n")
        f.write(f"{x0 - margin!r} {x1 + margin!r} xlo xhi\n{y0 - margin!r} {y1 + margin!r} ylo yhi\n")
        f.write("-0.5 0.5 zlo zhi\n\nAtoms # body\n\n")
        for g in d["grains"]:
            _, a, _ = shapes[g["shape"] - 1]
            m = g["density"] * a * g["size"] ** 2
            f.write(f"{g['tag']} 1 1 {m!r} {g['x']!r} {g['y']!r} 0\n")
        f.write("\nBodies\n\n")
        for g in d["grains"]:
            pts, _, j = shapes[g["shape"] - 1]
            s, c, sn = g["size"], math.cos(g["theta"]), math.sin(g["theta"])
            world = [(s * (c * x - sn * y), s * (sn * x + c * y)) for x, y in pts]
            verts = shrink(world, r)
            izz = g["density"] * j * s ** 4
            f.write(f"{g['tag']} 1 {6 + 3 * len(verts) + 1}\n{len(verts)}\n")
            f.write(f"{0.5 * izz!r} {0.5 * izz!r} {izz!r} 0 0 0\n")
            for vx, vy in verts:
                f.write(f"{vx!r} {vy!r} 0\n")
            f.write(f"{2.0 * r!r}\n")
    print(f"hex_data.py: {dst}: {len(d['grains'])} bodies, up to {nmax} vertices, rounding {r}")


def main():
    if len(sys.argv) == 4 and sys.argv[1] == "rescale":
        rescale(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 5 and sys.argv[1] == "lammps":
        lammps(sys.argv[2], sys.argv[3], float(sys.argv[4]))
    elif len(sys.argv) == 3 and sys.argv[1] == "info":
        d = read(sys.argv[2])
        areas = [polygon_moments(s["points"])[0] for s in d["shapes"]]
        m_min = min(g["density"] * areas[g["shape"] - 1] * g["size"] ** 2 for g in d["grains"])
        print(*d["box"]["x"], *d["box"]["y"], repr(m_min))
    else:
        raise SystemExit(__doc__)


if __name__ == "__main__":
    main()
