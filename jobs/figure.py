#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Figures of one phistar packing (an H5MD state file): the paper's Figure 1 (a plane section) and Figure 2 (a 3-D view).

    /usr/bin/python3 jobs/figure.py FINAL.h5 --section z=0.5 -o section.png [--size 800x800]
    /usr/bin/python3 jobs/figure.py FINAL.h5 --perspective -o view.png [--size 800x800]

The file is read with h5py: /particles/all/position [N][3] (Cartesian, wrapped into the cell here),
/particles/all/diameter [N], /particles/all/species [N] (0 = smallest), /particles/all/box/edges [3]
(orthorhombic, periodic in all three) and /observables/packing_fraction (Φ, computed from the grains if absent).

--section AXIS=C cuts the cell with the plane AXIS = C·L_AXIS (AXIS x, y or z; C in [0, 1)). Every grain whose sphere
the plane cuts, directly or through its periodic image across the face, is a disc of the cut radius √(R² − d²) at its
in-plane position, filled by species colour; where a disc crosses an edge of the cell's rectangle its periodic images
are drawn too, hatched in a lighter tint. The number of grains cut (each once, images not counted) is printed.
--perspective draws shaded spheres in perspective (painter's algorithm on projected discs, ordered by the power of the
eye with respect to each sphere, which is exact for spheres that do not intersect) and the cell's 12 edges (the three
hidden ones dashed, behind the grains).
--size WxH is the PNG's size in pixels, exactly (default 800x800). Bad input exits 2 with a message, never a traceback.
Uses Debian's numpy, matplotlib and h5py (python3-h5py).
"""
import argparse
import collections
import math
import os
import re
import sys
import time

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.colors import to_rgb  # noqa: E402
from matplotlib.patches import Patch, Rectangle  # noqa: E402

AXES = "xyz"
REQUIRED = ("/particles/all/position", "/particles/all/diameter", "/particles/all/species", "/particles/all/box/edges")
PHI = "/observables/packing_fraction"
SIZE_RANGE = (16, 16384)  # pixels per side
PALETTE = ["#3a6fb0", "#e0812d", "#3b9a4b", "#c2403d", "#8a66b5", "#8c5a4a", "#d173b6", "#7f7f7f"]

Disc = collections.namedtuple("Disc", "index centre radius is_image")


class InputError(Exception):
    """Bad input: the message says which file or option, what is wrong and what is allowed."""


# ---------------------------------------------------------------------------------------------------- reading


def load_state(path):
    """positions (wrapped into [0, L)), diameters, species, edges and Φ of a phistar state file; InputError if it is not one."""
    try:
        import h5py
    except ImportError:
        raise InputError("h5py is not installed for this interpreter (Debian: apt-get install python3-h5py)")
    if not os.path.exists(path):
        raise InputError(f"{path}: no such file")
    if os.path.isdir(path):
        raise InputError(f"{path}: is a directory, not a phistar state file (.h5)")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise InputError(f"{path}: not an HDF5 file ({e})")
    with f:
        missing = [d for d in REQUIRED if not isinstance(f.get(d), h5py.Dataset)]
        if missing:
            raise InputError(f"{path}: not a phistar state file: missing dataset {', '.join(missing)} "
                             f"(a state file has {', '.join(REQUIRED)} and {PHI})")
        try:
            pos = np.asarray(f[REQUIRED[0]][()], dtype=float)
            dia = np.asarray(f[REQUIRED[1]][()], dtype=float)
            spe = np.asarray(f[REQUIRED[2]][()])
            edges = np.asarray(f[REQUIRED[3]][()], dtype=float)
            phi = float(f[PHI][()]) if isinstance(f.get(PHI), h5py.Dataset) else None
        except (TypeError, ValueError, OSError) as e:
            raise InputError(f"{path}: not a phistar state file: unreadable dataset ({e})")
    n = len(dia) if dia.ndim == 1 else -1
    problems = []
    if pos.ndim != 2 or pos.shape[1:] != (3,) or pos.shape[0] == 0:
        problems.append(f"{REQUIRED[0]} has shape {pos.shape}, expected [N][3] with N > 0")
    elif pos.shape[0] != n:
        problems.append(f"{REQUIRED[1]} has shape {dia.shape}, expected [{pos.shape[0]}]")
    elif spe.shape != (n,) or not np.issubdtype(spe.dtype, np.integer):
        problems.append(f"{REQUIRED[2]} has shape {spe.shape} and type {spe.dtype}, expected [{n}] integers")
    if edges.shape != (3,):
        problems.append(f"{REQUIRED[3]} has shape {edges.shape}, expected [3]")
    if not problems:
        if not (np.all(np.isfinite(edges)) and np.all(edges > 0)):
            problems.append(f"{REQUIRED[3]} = {edges.tolist()}, expected three positive lengths")
        if not np.all(np.isfinite(pos)):
            problems.append(f"{REQUIRED[0]} has non-finite values")
        if not (np.all(np.isfinite(dia)) and np.all(dia > 0)):
            problems.append(f"{REQUIRED[1]} has values that are not positive")
        if np.any(spe < 0):
            problems.append(f"{REQUIRED[2]} has negative values")
    if problems:
        raise InputError(f"{path}: not a phistar state file: " + "; ".join(problems))
    if phi is None:
        phi = float(np.sum(math.pi / 6 * dia ** 3) / np.prod(edges))
    return {"position": wrap(pos, edges), "diameter": dia, "species": spe.astype(int), "edges": edges, "phi": phi,
            "n": n}


def wrap(positions, edges):
    """Positions folded into [0, L) per axis (round-off outside the cell included)."""
    edges = np.asarray(edges, dtype=float)
    x = np.asarray(positions, dtype=float)
    x = x - edges * np.floor(x / edges)
    return np.where(x >= edges, x - edges, np.where(x < 0, 0.0, x))


# ---------------------------------------------------------------------------------------------------- section


def parse_section(text):
    """'z=0.5' → (2, 0.5); InputError unless AXIS is x, y or z and the fraction is in [0, 1)."""
    allowed = "expected AXIS=FRACTION with AXIS x, y or z and FRACTION in [0, 1), e.g. z=0.5"
    m = re.fullmatch(r"\s*([xyzXYZ])\s*=\s*(\S+)\s*", text or "")
    if not m:
        raise InputError(f"--section {text!r}: bad syntax, {allowed}")
    try:
        c = float(m.group(2))
    except ValueError:
        raise InputError(f"--section {text!r}: {m.group(2)!r} is not a number, {allowed}")
    if not 0.0 <= c < 1.0:
        raise InputError(f"--section {text!r}: the fraction {c:g} is outside [0, 1), {allowed}")
    return AXES.index(m.group(1).lower()), c


def plane_axes(axis):
    """The two in-plane axes of the section normal to `axis`, in increasing order: x → (y, z), y → (x, z), z → (x, y)."""
    return tuple(k for k in range(3) if k != axis)


def cut_grains(positions, diameters, edges, axis, fraction):
    """Indices of the grains whose sphere the plane axis = fraction·L_axis cuts (periodic images across the face
    included, each grain once) and the signed distance d of the nearest image of each centre from the plane. Where a
    grain is wider than half the cell it may cut the plane through two images too; they are concentric in the plane and
    the nearest gives the larger disc, which covers the other."""
    edges = np.asarray(edges, dtype=float)
    L = edges[axis]
    x = wrap(positions, edges)[:, axis]
    d = x - fraction * L
    d -= L * np.round(d / L)  # nearest image across the face; |d| ≤ L/2
    radius = 0.5 * np.asarray(diameters, dtype=float)
    index = np.flatnonzero(np.abs(d) < radius)  # a tangent plane (|d| = R) cuts nothing
    return index, d[index]


def section_discs(positions, diameters, edges, axis, fraction):
    """The section's discs: a list of Disc(index, centre (u, v), radius, is_image). One disc with is_image False per
    grain cut (centre in the cell's rectangle [0, L_u) × [0, L_v)), then, for each disc that crosses an edge of the
    rectangle, its periodic images that reach into the rectangle (is_image True). (u, v) are the axes plane_axes(axis)."""
    edges = np.asarray(edges, dtype=float)
    iu, iv = plane_axes(axis)
    Lu, Lv = edges[iu], edges[iv]
    index, d = cut_grains(positions, diameters, edges, axis, fraction)
    radius = np.sqrt(np.maximum((0.5 * np.asarray(diameters, dtype=float)[index]) ** 2 - d ** 2, 0.0))
    inplane = wrap(positions, edges)[index][:, [iu, iv]]
    discs = [Disc(int(i), (float(u), float(v)), float(r), False) for i, (u, v), r in zip(index, inplane, radius)]
    if len(index):
        mu = int(math.ceil(radius.max() / Lu)) + 1
        mv = int(math.ceil(radius.max() / Lv)) + 1
        for i, (u, v), r in zip(index, inplane, radius):
            if r <= min(u, Lu - u, v, Lv - v):
                continue  # inside the rectangle
            for su in range(-mu, mu + 1):
                for sv in range(-mv, mv + 1):
                    if su == 0 and sv == 0:
                        continue
                    cu, cv = u + su * Lu, v + sv * Lv
                    # distance from the image's centre to the rectangle
                    du = max(0.0, -cu, cu - Lu)
                    dv = max(0.0, -cv, cv - Lv)
                    if du * du + dv * dv < r * r:
                        discs.append(Disc(int(i), (float(cu), float(cv)), float(r), True))
    return discs


# ---------------------------------------------------------------------------------------------------- drawing


def new_figure(size):
    """A figure of exactly size = (W, H) pixels, its dpi (100 at 800 × 800, growing as the square root of the smaller
    side, so text stays legible on small figures and not oversized on large ones) and line(w): the line width in points
    that is w points at 800 × 800, scaled with the figure."""
    w, h = size
    dpi = 100.0 * math.sqrt(min(w, h) / 800.0)
    # + 0.25 px: Agg truncates W/dpi·dpi, which round-off may put just below W
    fig = plt.figure(figsize=((w + 0.25) / dpi, (h + 0.25) / dpi), dpi=dpi)
    return fig, dpi, lambda width: width * min(w, h) / 800.0 * 100.0 / dpi


def axes_rect(size, dpi, left, bottom, right, top):
    """[left, bottom, width, height] in figure fractions for margins given in points (text is sized in points)."""
    w, h = size[0] * 72.0 / dpi, size[1] * 72.0 / dpi
    return [left / w, bottom / h, max(1 - (left + right) / w, 0.05), max(1 - (bottom + top) / h, 0.05)]


def species_colours(species):
    return {s: to_rgb(PALETTE[k % len(PALETTE)]) for k, s in enumerate(sorted(set(species.tolist())))}


def species_legend(state):
    """Proxy patches: one per species (in species order), with its diameter(s) and count."""
    out = []
    colours = species_colours(state["species"])
    for s, c in colours.items():
        sel = state["species"] == s
        d = np.unique(np.round(state["diameter"][sel], 6))
        dtxt = f"d = {d[0]:g}" if len(d) == 1 else f"d = {d.min():g}–{d.max():g}"
        out.append(Patch(facecolor=c, edgecolor=tuple(0.5 * np.array(c)), label=f"{dtxt} ({sel.sum()} grains)"))
    return out


def ellipse_collection(ax, centres, diameters, **kw):
    """Circles of the given diameters in data units, drawn in the order given."""
    args = dict(units="xy", offsets=np.asarray(centres).reshape(-1, 2))
    try:
        return EllipseCollection(diameters, diameters, np.zeros(len(diameters)), offset_transform=ax.transData,
                                 **args, **kw)
    except TypeError:  # matplotlib < 3.6
        return EllipseCollection(diameters, diameters, np.zeros(len(diameters)), transOffset=ax.transData, **args, **kw)


def draw_section(state, axis, fraction, output, size=(800, 800)):
    """Figure 1: the section axis = fraction·L_axis. Returns the number of grains cut."""
    edges = state["edges"]
    iu, iv = plane_axes(axis)
    Lu, Lv = edges[iu], edges[iv]
    discs = section_discs(state["position"], state["diameter"], edges, axis, fraction)
    ncut = sum(not d.is_image for d in discs)
    colours = species_colours(state["species"])

    fig, dpi, line = new_figure(size)
    ax = fig.add_axes(axes_rect(size, dpi, 52, 56, 12, 38))
    pad = 0.02 * max(Lu, Lv)
    lo_u = min([0.0] + [d.centre[0] - d.radius for d in discs]) - pad
    hi_u = max([Lu] + [d.centre[0] + d.radius for d in discs]) + pad
    lo_v = min([0.0] + [d.centre[1] - d.radius for d in discs]) - pad
    hi_v = max([Lv] + [d.centre[1] + d.radius for d in discs]) + pad
    ax.set_xlim(lo_u, hi_u)
    ax.set_ylim(lo_v, hi_v)
    ax.set_aspect("equal", adjustable="box")
    lw = line(0.6)
    for images in (True, False):
        for s in colours:
            sel = [d for d in discs if d.is_image == images and state["species"][d.index] == s]
            if not sel:
                continue
            base = np.array(colours[s])
            face = 0.3 * base + 0.7 if images else base
            edge = 0.55 * base
            # the hatch colour is taken from rcParams when a collection is made, its width when it is drawn
            with matplotlib.rc_context({"hatch.color": tuple(0.5 * base + 0.3), "hatch.linewidth": 0.7 * lw}):
                coll = ellipse_collection(ax, [d.centre for d in sel], np.array([2 * d.radius for d in sel]),
                                          facecolors=[face], edgecolors=[edge], linewidths=lw,
                                          zorder=2 if images else 3)
                if images:
                    coll.set_hatch("////")
                    coll.set_linestyle((0, (2, 1.5)))
                ax.add_collection(coll)
    ax.add_patch(Rectangle((0, 0), Lu, Lv, fill=False, edgecolor="black", linewidth=line(1.6), zorder=4))
    ax.set_xlabel(f"{AXES[iu]}   (cell edge L{iu + 1} = {Lu:.4g})")
    ax.set_ylabel(f"{AXES[iv]}   (cell edge L{iv + 1} = {Lv:.4g})")
    a0 = fraction * edges[axis]
    ax.set_title(f"Section {AXES[axis]} = {fraction:g}·L{axis + 1} ({AXES[axis]} = {a0:.4g}),  Φ = {state['phi']:.4f}\n"
                 f"N = {state['n']},  {ncut} grains cut", fontsize=11)
    handles = species_legend(state)
    if any(d.is_image for d in discs):
        handles.append(Patch(facecolor="#e8e8e8", edgecolor="#808080", hatch="////", linestyle="--",
                             label="periodic image"))
    fig.legend(handles=handles, loc="lower center", ncol=min(4, len(handles)), fontsize=8.5, frameon=False, borderaxespad=0.3)
    save(fig, output, dpi)
    return ncut


def camera(edges, azimuth=35.0, elevation=22.0, distance=2.6):
    """Eye, orthonormal camera basis (right, up, forward) looking at the cell's centre from distance × the diagonal."""
    target = 0.5 * edges
    a, e = math.radians(azimuth), math.radians(elevation)
    direction = np.array([math.cos(e) * math.cos(a), -math.cos(e) * math.sin(a), math.sin(e)])
    eye = target + distance * np.linalg.norm(edges) * direction
    forward = (target - eye) / np.linalg.norm(target - eye)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    return eye, right, up, forward


def project(points, eye, right, up, forward):
    """Pinhole projection (focal length 1): screen (x, y) and the depth along the view axis."""
    rel = np.asarray(points, dtype=float) - eye
    z = rel @ forward
    return np.stack([rel @ right / z, rel @ up / z], axis=1), z


def painter_order(positions, radii, eye):
    """Far to near by the power of the eye with respect to each sphere, |c − eye|² − R²: along any ray that meets two
    disjoint spheres, the product of the distances to the two crossings is the power, so the nearer sphere has the
    smaller power and the order is exact."""
    power = np.sum((positions - eye) ** 2, axis=1) - radii ** 2
    return np.argsort(-power, kind="stable")


SHADING_LAYERS = 16


def shaded_layers(base, layers=SHADING_LAYERS):
    """For each layer t (outer → inner): relative radius, offset towards the light (×R, screen up-left) and colour
    factors, approximating diffuse light plus a soft highlight."""
    t = np.linspace(0.0, 1.0, layers)
    rel_radius = 1.0 - 0.86 * t
    offset = 0.38 * t
    diffuse = 0.42 + 0.58 * np.sqrt(t)
    highlight = np.clip((t - 0.55) / 0.45, 0.0, 1.0) ** 1.5 * 0.55
    colours = diffuse[None, :, None] * np.asarray(base)[:, None, :]
    colours = colours * (1 - highlight[None, :, None]) + highlight[None, :, None]
    return rel_radius, offset, colours


def draw_perspective(state, output, size=(800, 800)):
    """Figure 2: shaded spheres in perspective and the cell's edges. Returns the seconds spent."""
    start = time.perf_counter()
    edges, pos = state["edges"], state["position"]
    radii = 0.5 * state["diameter"]
    eye, right, up, forward = camera(edges)
    xy, z = project(pos, eye, right, up, forward)
    r = radii / z  # screen radius
    order = painter_order(pos, radii, eye)
    colours = species_colours(state["species"])
    base = np.array([colours[s] for s in state["species"][order]])
    rel_radius, offset, layer_colours = shaded_layers(base)
    k = len(rel_radius)
    light = np.array([-0.62, 0.78])
    centres = xy[order][:, None, :] + (offset[None, :, None] * r[order][:, None, None]) * light
    diameters = 2 * r[order][:, None] * rel_radius[None, :]
    corners = np.array([[i, j, l] for i in (0, 1) for j in (0, 1) for l in (0, 1)], dtype=float) * edges
    cxy, _ = project(corners, eye, right, up, forward)

    fig, dpi, line = new_figure(size)
    ax = fig.add_axes(axes_rect(size, dpi, 6, 20, 6, 24))
    ax.set_axis_off()
    ext = np.concatenate([cxy, xy - r[:, None], xy + r[:, None]])
    lo, hi = ext.min(axis=0), ext.max(axis=0)
    mid, span = 0.5 * (lo + hi), 1.04 * (hi - lo)
    # limits of the axes' own aspect, so the equal aspect crops nothing
    bbox = ax.get_position()
    box_px = np.array([bbox.width * size[0], bbox.height * size[1]])
    px = float(np.min(box_px / span))  # pixels per screen unit
    half = 0.5 * box_px / px
    ax.set_xlim(mid[0] - half[0], mid[0] + half[0])
    ax.set_ylim(mid[1] - half[1], mid[1] + half[1])
    ax.set_aspect("equal", adjustable="box")
    # a thin dark rim on the outer layer where a sphere is a few pixels across, none below
    rim = np.where(r[order] * px > 2.5, line(0.25), 0.0)
    lws = np.zeros((len(order), k))
    lws[:, 0] = rim
    edgecols = np.zeros((len(order), k, 4))
    edgecols[:, 0, :3] = 0.3 * base
    edgecols[:, 0, 3] = 1.0
    coll = ellipse_collection(ax, centres.reshape(-1, 2), diameters.ravel(), facecolors=layer_colours.reshape(-1, 3),
                              edgecolors=edgecols.reshape(-1, 4), linewidths=lws.ravel(), zorder=2)
    ax.add_collection(coll)
    # the 12 edges: hidden ones (both faces turned away from the eye) dashed behind the grains, the others on top
    lw = line(1.2)
    for a in range(3):
        for b in (0, 1):
            for c in (0, 1):
                p, q = np.zeros(3), np.zeros(3)
                o1, o2 = [x for x in range(3) if x != a]
                p[o1] = q[o1] = b * edges[o1]
                p[o2] = q[o2] = c * edges[o2]
                q[a] = edges[a]
                facing = [eye[o1] > edges[o1] if b else eye[o1] < 0, eye[o2] > edges[o2] if c else eye[o2] < 0]
                pts, _ = project(np.stack([p, q]), eye, right, up, forward)
                if any(facing):
                    ax.plot(pts[:, 0], pts[:, 1], color="black", lw=lw, zorder=3, solid_capstyle="round")
                else:
                    ax.plot(pts[:, 0], pts[:, 1], color="0.35", lw=0.7 * lw, ls=(0, (4, 3)), zorder=1)
    ax.set_title(f"N = {state['n']},  Φ = {state['phi']:.4f},  cell {' × '.join(f'{e:.4g}' for e in edges)}",
                 fontsize=11)
    fig.legend(handles=species_legend(state), loc="lower center", ncol=min(4, len(colours)), fontsize=8.5, frameon=False,
               borderaxespad=0.3)
    save(fig, output, dpi)
    return time.perf_counter() - start


def save(fig, output, dpi):
    try:
        fig.savefig(output, dpi=dpi, format="png")
    finally:
        plt.close(fig)


# ---------------------------------------------------------------------------------------------------- command line


def parse_size(text):
    """'800x600' → (800, 600); InputError unless both are integers in SIZE_RANGE."""
    lo, hi = SIZE_RANGE
    m = re.fullmatch(r"\s*(\d+)\s*[xX×]\s*(\d+)\s*", text or "")
    if not m or not all(lo <= int(g) <= hi for g in m.groups()):
        raise InputError(f"--size {text!r}: expected WxH in pixels, W and H integers in [{lo}, {hi}], e.g. 800x800")
    return int(m.group(1)), int(m.group(2))


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        raise InputError(message)


def main(argv=None):
    ap = _Parser(prog="figure.py", description=__doc__.split("\n")[0])
    ap.add_argument("state", help="phistar state file (H5MD), e.g. FINAL.h5")
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--section", metavar="AXIS=C", help="plane section AXIS = C·L_AXIS, AXIS x|y|z, C in [0, 1)")
    mode.add_argument("--perspective", action="store_true", help="3-D view of the packing")
    ap.add_argument("-o", "--output", required=True, help="output PNG")
    ap.add_argument("--size", default="800x800", help="WxH in pixels (default 800x800)")
    try:
        args = ap.parse_args(argv)
        size = parse_size(args.size)
        section = parse_section(args.section) if args.section is not None else None
        if not args.output.lower().endswith(".png"):
            raise InputError(f"-o {args.output}: the output must be a .png file")
        outdir = os.path.dirname(os.path.abspath(args.output))
        if not os.path.isdir(outdir):
            raise InputError(f"-o {args.output}: no directory {outdir}")
        state = load_state(args.state)
        if section:
            ncut = draw_section(state, *section, args.output, size)
            print(f"{args.state}: section {AXES[section[0]]}={section[1]:g}: {ncut} grains cut")
        else:
            seconds = draw_perspective(state, args.output, size)
            print(f"{args.state}: perspective view of {state['n']} grains in {seconds:.2f} s")
        print(f"wrote {args.output} ({size[0]}x{size[1]})")
    except InputError as e:
        print(f"figure.py: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"figure.py: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
