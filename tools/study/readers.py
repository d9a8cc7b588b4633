"""Readers of the files a study sample writes (LAMMPS `fix ave/time` formats) into numpy.

A sample folder OUT/TAG (TAG = shape_alpha_state_seed_NN) holds series.txt (scalar mode),
orientation.txt (vector mode), vtk/ snapshots and `done` when complete.
"""
import glob
import os
import re
import xml.etree.ElementTree as ET

import numpy as np

TAG = re.compile(r"^(?P<shape>[A-Za-z]+)_(?P<alpha>[0-9.]+)_(?P<state>dense|loose)_"
                 r"(?P<seed>\d+)_N(?P<n>\d+)$")


def read_scalar(path):
    """A `fix ave/time` scalar-mode file -> (names, data).

    names: the column names of the last '#' header line (the first, 'TimeStep', included);
    data: a 2-D float array, one row per output line. Columns are meant to be taken by name
    (see `column`), never by position.
    """
    names = None
    rows = []
    with open(path) as f:
        for line in f:
            s = line.strip()
            if not s:
                continue
            if s.startswith("#"):
                names = s[1:].split()
                continue
            rows.append([float(w) for w in s.split()])
    if names is None:
        raise ValueError(f"{path}: no '#' header line naming the columns")
    data = np.array(rows, dtype=float).reshape(-1, len(names))
    return names, data


class Series:
    """series.txt by column name: s['v_eta'], s['c_ct[13]'], s.steps, len(s)."""

    def __init__(self, path):
        self.path = path
        self.names, self.data = read_scalar(path)
        self.index = {n: k for k, n in enumerate(self.names)}

    def __getitem__(self, name):
        if name not in self.index:
            raise KeyError(f"{self.path}: no column {name!r} (have {' '.join(self.names)})")
        return self.data[:, self.index[name]]

    def __contains__(self, name):
        return name in self.index

    def __len__(self):
        return self.data.shape[0]

    @property
    def steps(self):
        return self.data[:, 0].astype(np.int64)


def read_vector(path):
    """A `fix ave/time` mode-vector file -> (steps, blocks, names).

    steps: int array (one per block); blocks: float array (nblocks, nrows) of the value column
    (the last column of each row line; the row index must run 1..nrows); names: the names of the
    third header line ('Row', then the value names).
    """
    steps, blocks, names = [], [], []
    with open(path) as f:
        lines = [l.split() for l in f if l.strip()]
    k = 0
    headers = []
    while k < len(lines) and lines[k][0].startswith("#"):
        headers.append(lines[k])
        k += 1
    if len(headers) >= 3:
        names = [w for w in headers[2][1:]]
    while k < len(lines):
        head = lines[k]
        if len(head) < 2:
            raise ValueError(f"{path}: bad block header {' '.join(head)!r}")
        step, nrows = int(head[0]), int(head[1])
        body = lines[k + 1:k + 1 + nrows]
        if len(body) < nrows:
            break  # a block being written: ignore it
        rows = [int(r[0]) for r in body]
        if rows != list(range(1, nrows + 1)):
            raise ValueError(f"{path}: block at step {step} rows are not 1..{nrows}")
        steps.append(step)
        blocks.append([float(r[-1]) for r in body])
        k += 1 + nrows
    if not blocks:
        return np.zeros(0, dtype=np.int64), np.zeros((0, 0)), names
    return np.array(steps, dtype=np.int64), np.array(blocks, dtype=float), names


ORIENTATION_CLASSES = ("all", "CE", "EE", "SC", "CC")


class Orientation:
    """orientation.txt: counts of contact points per normal-direction bin over [0, 180) degrees.

    hist(cls, block) -> the B counts of class cls ('all', 'CE', 'EE', 'SC', 'CC') at a block;
    the vector holds 5 B rows in that class order.
    """

    def __init__(self, path):
        self.path = path
        self.steps, self.blocks, _ = read_vector(path)
        nrows = self.blocks.shape[1] if self.blocks.size else 0
        if nrows % len(ORIENTATION_CLASSES):
            raise ValueError(f"{path}: {nrows} rows is not a multiple of 5")
        self.bins = nrows // len(ORIENTATION_CLASSES)

    def hist(self, cls, block):
        c = ORIENTATION_CLASSES.index(cls)
        return self.blocks[block, c * self.bins:(c + 1) * self.bins]

    def theta_centres(self):
        """Bin centres in degrees."""
        width = 180.0 / self.bins
        return (np.arange(self.bins) + 0.5) * width


def parse_tag(name):
    """'clump_0.3_dense_1_N500' -> dict(shape, alpha (float), state, seed (int), n (int)), or None."""
    m = TAG.match(name)
    if not m:
        return None
    d = m.groupdict()
    return dict(shape=d["shape"], alpha=float(d["alpha"]), state=d["state"],
                seed=int(d["seed"]), n=int(d["n"]))


def read_done(path):
    """`done`: 'key value key value ...' -> dict of floats."""
    with open(path) as f:
        words = f.read().split()
    return {words[k]: float(words[k + 1]) for k in range(0, len(words) - 1, 2)}


def read_cost(path):
    out = {}
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                w = line.split()
                if len(w) >= 2:
                    out[w[0]] = float(w[1])
    return out


def find_samples(campaign_dirs):
    """(complete, incomplete) lists of sample folders under the campaign folders.

    A sample folder is a direct child whose name parses as a TAG (or which has a series.txt);
    it is complete when it holds `done`.
    """
    complete, incomplete = [], []
    for top in campaign_dirs:
        for entry in sorted(os.listdir(top)):
            path = os.path.join(top, entry)
            if not os.path.isdir(path):
                continue
            if parse_tag(entry) is None and not os.path.exists(os.path.join(path, "series.txt")):
                continue
            ok = os.path.exists(os.path.join(path, "done")) and \
                os.path.exists(os.path.join(path, "series.txt"))
            (complete if ok else incomplete).append(path)
    return complete, incomplete


def pvd_entries(path):
    """[(time, file path)] of a .pvd collection, in order."""
    root = ET.parse(path).getroot()
    out = []
    for d in root.find("Collection").findall("DataSet"):
        out.append((float(d.get("timestep", "nan")), os.path.join(os.path.dirname(path), d.get("file"))))
    return out


def read_strain_map(sample_dir, which=-1):
    """The Delaunay strain snapshot (default: the last) -> (xy (n,2), triangles (m,3), I_d (m,), step).

    Read with VTK's Python: points, the triangle cells and the cell array I_d.
    """
    import vtk
    from vtk.util import numpy_support
    pvd = os.path.join(sample_dir, "vtk", "sample_strain.pvd")
    if os.path.exists(pvd):
        files = [f for _, f in pvd_entries(pvd)]
    else:
        files = sorted(glob.glob(os.path.join(sample_dir, "vtk", "sample_strain.*.vtp")))
    if not files:
        raise FileNotFoundError(f"{sample_dir}: no vtk/sample_strain.*.vtp")
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(files[which])
    reader.Update()
    poly = reader.GetOutput()
    xy = numpy_support.vtk_to_numpy(poly.GetPoints().GetData())[:, :2].copy()
    cells = numpy_support.vtk_to_numpy(poly.GetPolys().GetData())
    tris = cells.reshape(-1, 4)
    if not np.all(tris[:, 0] == 3):
        raise ValueError(f"{files[which]}: cells are not all triangles")
    idd = numpy_support.vtk_to_numpy(poly.GetCellData().GetArray("I_d")).astype(float)
    step_arr = poly.GetFieldData().GetArray("Step")
    step = int(step_arr.GetValue(0)) if step_arr is not None else None
    return xy, tris[:, 1:].astype(np.int64), idd, step
