#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Paired comparison of two runs of the same samples: a protocol experiment against its baseline.

    /usr/bin/python3 jobs/paired.py BASE_DIR VARIANT_DIR [--json OUT.json]

Each directory is a series (or a part of one) written by `phistar run`: sample-KKKK/result.json. Sample k of
both runs draws random stream k of the job seed, so the two differ only by the job keys the experiment changed.
Prints, for the samples present in both: ⟨Φ*⟩ of each, the mean paired difference with its standard error
and their ratio, and the same for z*, z22 (mixtures), the crystal-like fraction, the DEM steps and τ to
equilibrium, and the collisions per grain of the agitation. A sample that did not reach equilibrium in either
run is listed and left out of the means; samples in one run only are named; runs whose samples hold different
systems (N, species) are refused (exit 2). Uses Debian's numpy.
"""
import argparse
import glob
import json
import math
import os
import re
import sys

import numpy as np

QUANTITIES = (  # (label, getter of result.json, format)
    ("Φ*", lambda r: r["phi_star"], ".6f"),
    ("z*", lambda r: r["statistics"]["z_star"], ".4f"),
    ("z22", lambda r: r["statistics"]["z"].get("22"), ".3f"),
    ("crystal-like %", lambda r: 100 * r["statistics"]["crystal_like_fraction"], ".2f"),
    ("DEM steps", lambda r: r["steps"], ".0f"),
    ("τ to equilibrium", lambda r: r["tau"], ".1f"),
    ("collisions / grain", lambda r: r["seed"].get("collisions_per_grain"), ".1f"),
)


def load(directory):
    """sample index → result.json of a series directory; ValueError when there is none or one is unreadable."""
    out = {}
    for path in sorted(glob.glob(os.path.join(directory, "sample-*", "result.json"))):
        name = os.path.basename(os.path.dirname(path))
        if not re.fullmatch(r"sample-[0-9]{4,}", name):
            continue  # not a sample folder phistar writes (e.g. a copy: sample-0003-bak)
        k = int(name.split("-")[1])
        if k in out:
            raise ValueError(f"{path}: a second folder for sample {k}")
        try:
            with open(path) as f:
                out[k] = json.load(f)
        except (OSError, ValueError) as e:
            raise ValueError(f"{path}: {e}") from None
        if "phi_star" not in out[k] or "equilibrated" not in out[k]:
            raise ValueError(f"{path}: not a finished sample (no phi_star / equilibrated)")
        if out[k].get("sample", k) != k:
            raise ValueError(f"{path}: result.json says sample {out[k]['sample']}, its folder {k}")
    if not out:
        raise ValueError(f"{directory}: no sample-*/result.json")
    return out


def system_of(result):
    """What must match for two samples to be the same system: N and the species (diameter, count)."""
    sysd = result.get("system", {})
    return sysd.get("grains"), [(x.get("diameter"), x.get("count")) for x in sysd.get("species", [])]


def compare(base, variant):
    """The paired statistics of the samples in both runs (dicts of load()). ValueError when a sample's system
    (N, species) differs between the runs: they are not the same samples."""
    common = sorted(set(base) & set(variant))
    for k in common:
        if system_of(base[k]) != system_of(variant[k]):
            raise ValueError(f"sample {k}: the runs hold different systems ({system_of(base[k])} against "
                             f"{system_of(variant[k])}): not the same samples")
    unequilibrated = [k for k in common if not (base[k]["equilibrated"] and variant[k]["equilibrated"])]
    used = [k for k in common if k not in unequilibrated]
    rows, skipped = [], []
    for label, get, fmt in QUANTITIES:
        try:
            a = [get(base[k]) for k in used]
            b = [get(variant[k]) for k in used]
        except (KeyError, TypeError):
            a = b = None
        if not used or a is None or any(x is None for x in a + b):
            skipped.append(label)
            continue
        a, b = np.array(a, float), np.array(b, float)
        d = b - a
        # One sample has no standard error: None (null in JSON, "—" in the table); neither has a ratio
        # when the differences have no spread beyond round-off of the values compared.
        sem = float(np.std(d, ddof=1)) / math.sqrt(len(d)) if len(d) > 1 else None
        noise = 1e-12 * max(1.0, float(np.max(np.abs(a))))
        rows.append({"quantity": label, "format": fmt, "base": float(np.mean(a)), "variant": float(np.mean(b)),
                     "difference": float(np.mean(d)), "difference_sem": sem,
                     "ratio": float(np.mean(d)) / sem if sem is not None and sem > noise else None,
                     "per_sample": d.tolist()})
    return {"samples": used, "unequilibrated": unequilibrated, "rows": rows, "skipped": skipped,
            "base_only": sorted(set(base) - set(variant)), "variant_only": sorted(set(variant) - set(base))}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("base", help="the baseline series directory")
    ap.add_argument("variant", help="the same samples under the experiment's job keys")
    ap.add_argument("--json", help="also write the comparison here")
    args = ap.parse_args(argv)
    try:
        base, variant = load(args.base), load(args.variant)
        c = compare(base, variant)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if not c["samples"]:
        print(f"error: no equilibrated sample is in both {args.base} and {args.variant}", file=sys.stderr)
        return 2
    print(f"{len(c['samples'])} paired samples ({', '.join(map(str, c['samples']))})"
          + (f"; left out, not equilibrated in one run: {c['unequilibrated']}" if c["unequilibrated"] else "")
          + (f"; in {args.base} only: {c['base_only']}" if c["base_only"] else "")
          + (f"; in {args.variant} only: {c['variant_only']}" if c["variant_only"] else ""))
    print("| quantity | base | variant | mean difference ± s.e. | difference / s.e. |\n|---|---|---|---|---|")
    for r in c["rows"]:
        f = r["format"]
        sem = "—" if r["difference_sem"] is None else f"{r['difference_sem']:.2g}"
        ratio = "—" if r["ratio"] is None else f"{r['ratio']:+.1f}"
        print(f"| {r['quantity']} | {r['base']:{f}} | {r['variant']:{f}} | {r['difference']:+.3g} ± {sem} | {ratio} |")
    if c["skipped"]:
        print(f"not in every sample of both runs, so not compared: {', '.join(c['skipped'])}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(c, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
