#!/usr/bin/env python3
"""Makes damaged copies of a valid state file, as a foreign, corrupt or hand-edited file would be,
for tests/reliability/state_files_test.sh. Each copy is OUTDIR/<name>.h5; the list printed is
"<name> <text the error must contain>", one per line.

usage: damage_state.py STATE.h5 OUTDIR       (Debian's /usr/bin/python3 with python3-h5py)
"""
import os
import shutil
import sys

import h5py
import numpy as np

ALL = "/particles/all/"


def replace(f, path, data):
    del f[path]
    f[path] = data


def edit(name):
    """Decorator: registers a damage that edits the copy in place."""
    def register(fn):
        DAMAGES.append((name, fn))
        return fn
    return register


DAMAGES = []

edit("nan_position")(lambda f: f[ALL + "position"].__setitem__((5, 1), np.nan))
edit("inf_position")(lambda f: f[ALL + "position"].__setitem__((0, 0), np.inf))
edit("far_position")(lambda f: f[ALL + "position"].__setitem__(
    (3, 2), 10 * f[ALL + "box/edges"][2]))
edit("nan_box")(lambda f: f[ALL + "box/edges"].__setitem__(1, np.nan))
edit("zero_box")(lambda f: f[ALL + "box/edges"].__setitem__(0, 0.0))
edit("negative_species")(lambda f: f[ALL + "species"].__setitem__(4, -3))
edit("species_7")(lambda f: f[ALL + "species"].__setitem__(4, 7))
edit("negative_diameters")(lambda f: replace(f, ALL + "diameter", -f[ALL + "diameter"][()]))
edit("nan_velocity")(lambda f: f[ALL + "velocity"].__setitem__((2, 2), np.nan))
edit("duplicate_ids")(lambda f: f[ALL + "id"].__setitem__(8, f[ALL + "id"][9]))
edit("position_two_columns")(lambda f: replace(f, ALL + "position", f[ALL + "position"][:, :2]))
edit("short_species")(lambda f: replace(f, ALL + "species", f[ALL + "species"][:-1]))
edit("no_job")(lambda f: f.__delitem__("/parameters/job"))
edit("foreign_job")(lambda f: replace(f, "/parameters/job", np.bytes_(
    f["/parameters/job"][()].decode().replace("n = 256", "n = 300"))))

EXPECTED = {
    "nan_position": "/particles/all/position: row 5 is not finite",
    "inf_position": "/particles/all/position: row 0 is not finite",
    "far_position": "/particles/all/position: row 3 lies at",
    "nan_box": "/particles/all/box/edges: edge 1 is nan",
    "zero_box": "/particles/all/box/edges: edge 0 is 0",
    "negative_species": "/particles/all/species: row 4 is -3",
    "species_7": "/particles/all/species: row 4 is 7",
    "negative_diameters": "/particles/all/diameter: row 0 is -",
    "nan_velocity": "/particles/all/velocity: row 2 is not finite",
    "duplicate_ids": "/particles/all/id: row 9: id",
    "position_two_columns": "/particles/all/position has 2 columns, 3 expected",
    "short_species": "/particles/all/species has 255 rows for 256 grains",
    "no_job": "missing /parameters/job",
    "foreign_job": "/particles/all/diameter: 256 grains, but the job's composition has 300",
}


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    source, outdir = argv[1], argv[2]
    os.makedirs(outdir, exist_ok=True)
    for name, damage in DAMAGES:
        path = os.path.join(outdir, name + ".h5")
        shutil.copyfile(source, path)
        with h5py.File(path, "r+") as f:
            damage(f)
        print(name, EXPECTED[name])
    # Not HDF5 at all, and an HDF5 file cut in half.
    with open(os.path.join(outdir, "not_hdf5.h5"), "w") as f:
        f.write("phistar? no\n")
    print("not_hdf5", "cannot open as an HDF5 file")
    with open(source, "rb") as f:
        data = f.read()
    with open(os.path.join(outdir, "truncated.h5"), "wb") as f:
        f.write(data[: len(data) // 2])
    print("truncated", "cannot open as an HDF5 file")


if __name__ == "__main__":
    main(sys.argv)
