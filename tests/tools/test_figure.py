#!/usr/bin/python3
# SPDX-License-Identifier: MIT
# jobs/figure.py: the section's discs (count, cut radii, periodic images) against analytic values and a brute-force
# count, both figures as PNGs of exactly the requested size from synthetic state files, and bad input → exit 2.
import math
import os
import subprocess
import sys
import tempfile
import time

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402

JOBS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "jobs")
sys.path.insert(0, JOBS)
import figure  # noqa: E402
from checks import check, finish  # noqa: E402

SCRIPT = os.path.join(JOBS, "figure.py")


def close(a, b, tol=1e-9):
    return abs(a - b) <= tol


def write_state(path, pos, dia, species, edges, phi=0.7, skip=()):
    """A state file in phistar's layout; `skip` leaves datasets out."""
    data = {"particles/all/position": np.asarray(pos, float), "particles/all/diameter": np.asarray(dia, float),
            "particles/all/species": np.asarray(species, np.int32),
            "particles/all/id": np.arange(len(dia), dtype=np.int64),
            "particles/all/box/edges": np.asarray(edges, float), "observables/packing_fraction": float(phi)}
    with h5py.File(path, "w") as f:
        for k, v in data.items():
            if k not in skip:
                f[k] = v


def run(*args):
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True, env=env, timeout=120)
    return p.returncode, p.stdout, p.stderr


# ---- (a) analytic section: plane z = 0.05·L3 = 0.6 in a 10 × 11 × 12 cell
edges = np.array([10.0, 11.0, 12.0])
grains = [  # centre, diameter, expected cut radius (None: not cut), expected image centres
    ((5.0, 5.0, 1.0), 2.0, math.sqrt(1 - 0.4 ** 2), []),               # interior, d = 0.4
    ((3.0, 7.0, 5.0), 2.0, None, []),                                     # far from the plane
    ((7.0, 4.0, 11.5), 3.0, math.sqrt(1.5 ** 2 - 1.1 ** 2), []),        # cuts only through its image across z = 0
    ((0.3, 6.0, 0.6), 2.0, 1.0, [(10.3, 6.0)]),                          # centred on the plane, crosses x = 0
    ((9.5, 10.7, 0.9), 2.0, math.sqrt(1 - 0.3 ** 2),                     # crosses x = L1 and y = L2: three images
     [(-0.5, 10.7), (9.5, -0.3), (-0.5, -0.3)]),
    ((5.0, 5.0, 6.0), 3.0, None, []),                                     # far from the plane
    ((-1e-13, 3.0, 0.8), 1.0, math.sqrt(0.25 - 0.2 ** 2), [(-1e-13, 3.0)]),  # just outside x = 0 by round-off
    ((2.0, 2.0, 1.6), 2.0, None, []),                                     # tangent to the plane: not cut
    ((8.9, 0.2, 12.3), 2.0, math.sqrt(1 - 0.3 ** 2), [(8.9, 11.2)]),    # z beyond L3 by 0.3, crosses y = 0
]
pos = np.array([g[0] for g in grains])
dia = np.array([g[1] for g in grains])
discs = figure.section_discs(pos, dia, edges, 2, 0.05)
primary = {d.index: d for d in discs if not d.is_image}
images = [d for d in discs if d.is_image]
want = {i for i, g in enumerate(grains) if g[2] is not None}
check(f"analytic section: grains cut {sorted(primary)} == {sorted(want)}", set(primary) == want)
check("analytic section: each grain counted once", len(primary) == sum(not d.is_image for d in discs))
for i in sorted(want):
    d = primary.get(i)
    check(f"grain {i}: cut radius {d.radius if d else None} == {grains[i][2]:.12f}", d is not None and close(d.radius, grains[i][2]))
    if d:
        u, v = np.mod(np.array(grains[i][0][:2]), edges[:2])
        check(f"grain {i}: in-plane centre {d.centre} == ({u:.4f}, {v:.4f}), the centre wrapped into the cell",
              0 <= d.centre[0] < 10 and 0 <= d.centre[1] < 11 and close(d.centre[0], u) and close(d.centre[1], v))
    got = sorted(im.centre for im in images if im.index == i)
    exp = sorted(grains[i][3])
    check(f"grain {i}: image discs {[tuple(round(c, 6) for c in g) for g in got]} == {exp}",
          len(got) == len(exp) and all(close(g[0], e[0]) and close(g[1], e[1]) for g, e in zip(got, exp)))
    check(f"grain {i}: its images are flagged and have its radius",
          all(im.is_image and close(im.radius, d.radius) for im in images if im.index == i) if d else False)
check("the image-only grain (2) is a primary disc, not an image", 2 in primary and not any(im.index == 2 for im in images))
check("no image of a grain that is not cut", all(im.index in want for im in images))

# other axes: the plane x = 0.2·L1 sees (y, z); y = 0.5·L2 sees (x, z)
d = figure.section_discs([[2.3, 3.0, 4.0]], [2.0], edges, 0, 0.2)
check("section x=0.2: in-plane (y, z) centre and radius", len(d) == 1 and d[0].centre == (3.0, 4.0) and close(d[0].radius, math.sqrt(1 - 0.09)))
d = figure.section_discs([[2.0, 5.0, 4.0]], [2.0], edges, 1, 0.5)
check("section y=0.5: in-plane (x, z) centre and radius", len(d) == 1 and d[0].centre == (2.0, 4.0) and close(d[0].radius, math.sqrt(0.75)))

# ---- (b) random configuration against brute force over images
rng = np.random.default_rng(7)
edges_r = np.array([8.0, 9.0, 10.0])
n = 2000
pos_r = rng.uniform(-0.01, 1.01, (n, 3)) * edges_r  # some slightly outside the cell
dia_r = rng.choice([0.6, 1.0, 2.5], n)
for axis, frac in [(2, 0.37), (0, 0.0), (1, 0.995)]:
    L, a0 = edges_r[axis], frac * edges_r[axis]
    brute = {}
    for i in range(n):
        gaps = [abs(pos_r[i, axis] + k * L - a0) for k in range(-2, 3)]
        if min(gaps) < dia_r[i] / 2:
            brute[i] = math.sqrt((dia_r[i] / 2) ** 2 - min(gaps) ** 2)
    discs = figure.section_discs(pos_r, dia_r, edges_r, axis, frac)
    prim = {d.index: d.radius for d in discs if not d.is_image}
    name = f"{'xyz'[axis]}={frac}"
    check(f"random {name}: {len(prim)} grains cut == brute force {len(brute)}", set(prim) == set(brute) and len(prim) == sum(not d.is_image for d in discs))
    check(f"random {name}: cut radii equal brute force", all(close(prim[i], brute[i]) for i in brute))
    # images: one per in-plane edge crossed, plus the diagonal one where the corner is inside the disc
    iu, iv = figure.plane_axes(axis)
    Lu, Lv = edges_r[iu], edges_r[iv]
    expected_images = 0
    for d in discs:
        if d.is_image:
            continue
        u, v = d.centre
        cu, cv = d.radius > min(u, Lu - u), d.radius > min(v, Lv - v)
        corner = math.hypot(min(u, Lu - u), min(v, Lv - v)) < d.radius
        expected_images += int(cu) + int(cv) + int(cu and cv and corner)
    check(f"random {name}: {sum(d.is_image for d in discs)} image discs == {expected_images} edge crossings",
          sum(d.is_image for d in discs) == expected_images)
    check(f"random {name}: primary centres inside the rectangle",
          all(0 <= d.centre[0] < Lu and 0 <= d.centre[1] < Lv for d in discs if not d.is_image))

# ---- (c) figures of exactly the requested size; (d) bad input
with tempfile.TemporaryDirectory() as tmp:
    state = os.path.join(tmp, "final.h5")
    m = 400
    small = rng.random(m) < 0.9
    write_state(state, rng.random((m, 3)) * [9.0, 10.0, 11.0], np.where(small, 1.0, 3.0), np.where(small, 0, 1), [9.0, 10.0, 11.0])
    for args, size in [(["--section", "z=0.5"], "640x480"), (["--section", "x=0.25"], "333x517"),
                       (["--perspective"], "517x333"), (["--perspective"], None)]:
        out = os.path.join(tmp, "fig.png")
        if os.path.exists(out):
            os.remove(out)
        rc, so, se = run(state, *args, "-o", out, *(["--size", size] if size else []))
        w, h = map(int, (size or "800x800").split("x"))
        ok = rc == 0 and os.path.exists(out) and os.path.getsize(out) > 0
        shape = mpimg.imread(out).shape if ok else None
        check(f"{' '.join(args)} --size {size}: exit 0 and a {w}×{h} PNG (rc {rc}, shape {shape}) {se.strip()[-200:]}",
              ok and shape[:2] == (h, w))
        if ok:
            img = mpimg.imread(out)
            check(f"{' '.join(args)}: the PNG is not blank", float(np.std(img[..., :3])) > 0.05)
        if args[0] == "--section" and ok:
            axis, frac = figure.parse_section(args[1])
            st = figure.load_state(state)
            ncut = sum(not d.is_image for d in figure.section_discs(st["position"], st["diameter"], st["edges"], axis, frac))
            check(f"{args[1]}: the tool prints the number of grains cut ({ncut})", f"{ncut} grains cut" in so)

    # N = 3·10⁴ in reasonable time
    big = os.path.join(tmp, "big.h5")
    nb = 30000
    db = np.where(rng.random(nb) < 0.035, 3.0, 1.0)
    lb = (np.sum(math.pi / 6 * db ** 3) / 0.7) ** (1 / 3)
    write_state(big, rng.random((nb, 3)) * lb, db, (db > 1).astype(int), [lb, lb, lb])
    t0 = time.perf_counter()
    rc, so, se = run(big, "--perspective", "-o", os.path.join(tmp, "big.png"))
    dt = time.perf_counter() - t0
    check(f"perspective of N = 30000 in {dt:.1f} s (< 30 s)", rc == 0 and dt < 30)

    # (d) bad input: exit 2, a message naming the problem, no traceback
    text = os.path.join(tmp, "notes.h5")
    with open(text, "w") as f:
        f.write("not hdf5\n")
    nodia = os.path.join(tmp, "nodia.h5")
    write_state(nodia, [[1, 1, 1]], [1.0], [0], [5, 5, 5], skip=("particles/all/diameter",))
    badedges = os.path.join(tmp, "badedges.h5")
    write_state(badedges, [[1, 1, 1]], [1.0], [0], [5, 5])
    out = os.path.join(tmp, "x.png")
    cases = [
        ("missing file", [os.path.join(tmp, "absent.h5"), "--section", "z=0.5", "-o", out], ["absent.h5", "no such file"]),
        ("not an HDF5 file", [text, "--perspective", "-o", out], ["notes.h5", "not an HDF5 file"]),
        ("missing dataset", [nodia, "--perspective", "-o", out], ["nodia.h5", "not a phistar state file", "/particles/all/diameter"]),
        ("edges of the wrong shape", [badedges, "--perspective", "-o", out], ["badedges.h5", "/particles/all/box/edges", "[3]"]),
        ("section axis w", [state, "--section", "w=0.5", "-o", out], ["--section", "w=0.5", "x, y or z"]),
        ("section fraction 1", [state, "--section", "z=1", "-o", out], ["--section", "outside [0, 1)"]),
        ("section fraction −0.1", [state, "--section", "z=-0.1", "-o", out], ["--section", "outside [0, 1)"]),
        ("section fraction nan", [state, "--section", "z=nan", "-o", out], ["--section", "outside [0, 1)"]),
        ("section not a number", [state, "--section", "z=half", "-o", out], ["--section", "not a number"]),
        ("section without =", [state, "--section", "z", "-o", out], ["--section", "AXIS=FRACTION"]),
        ("size without x", [state, "--perspective", "--size", "800", "-o", out], ["--size", "WxH"]),
        ("size 0", [state, "--perspective", "--size", "0x800", "-o", out], ["--size", "WxH"]),
        ("size not numbers", [state, "--perspective", "--size", "axb", "-o", out], ["--size", "WxH"]),
        ("neither --section nor --perspective", [state, "-o", out], ["--section", "--perspective"]),
        ("output not PNG", [state, "--perspective", "-o", os.path.join(tmp, "x.jpg")], ["x.jpg", ".png"]),
        ("output directory missing", [state, "--perspective", "-o", os.path.join(tmp, "no", "x.png")], ["no directory"]),
    ]
    for name, args, words in cases:
        rc, so, se = run(*args)
        check(f"bad input, {name}: exit 2 (got {rc}), message names it: {se.strip().splitlines()[-1] if se.strip() else ''!r}",
              rc == 2 and all(w in se for w in words) and "Traceback" not in se)
    check("no figure written on bad input", not os.path.exists(out))
finish()
