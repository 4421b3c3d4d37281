#!/usr/bin/env python3
"""Paired comparison of two series of the same seeds run two ways (e.g. a DEM option on and off):
   bench/compare_series.py REFERENCE_DIR OTHER_DIR
Reads sample-*/result.json of both, pairs samples by number, and prints per sample Φ*, steps and τ, then the
mean, standard deviation and standard error of the paired Φ* differences and the step counts (mean, median).
Standard library only."""
import glob
import json
import os
import statistics as st
import sys


def load(folder):
    out = {}
    for path in glob.glob(os.path.join(folder, "sample-*", "result.json")):
        with open(path) as f:
            r = json.load(f)
        out[r["sample"]] = r
    return out


def main(argv):
    if len(argv) != 3:
        sys.exit(__doc__)
    a, b = load(argv[1]), load(argv[2])
    keys = sorted(set(a) & set(b))
    if len(keys) < 2:
        sys.exit(f"error: {argv[1]} and {argv[2]} share {len(keys)} finished samples; need at least 2")
    print("sample  phi_ref    phi_other  diff       steps_ref steps_other  tau_ref tau_other")
    for k in keys:
        print(f"{k:6d}  {a[k]['phi_star']:.6f}  {b[k]['phi_star']:.6f}  {b[k]['phi_star'] - a[k]['phi_star']:+.2e}"
              f"  {a[k]['steps']:9d} {b[k]['steps']:11d}  {a[k]['tau']:7.1f} {b[k]['tau']:9.1f}")
    d = [b[k]["phi_star"] - a[k]["phi_star"] for k in keys]
    n = len(d)
    print(f"paired Phi* difference (other - ref) over {n} samples: mean {st.mean(d):+.2e}, sd {st.stdev(d):.2e}, "
          f"sem {st.stdev(d) / n ** 0.5:.1e}; {sum(x > 0 for x in d)} above, {sum(abs(x) > 5e-4 for x in d)} beyond 5e-4")
    for name, key in (("steps", "steps"), ("tau", "tau")):
        ra, rb = [a[k][key] for k in keys], [b[k][key] for k in keys]
        print(f"{name}: ref mean {st.mean(ra):.4g} median {st.median(ra):.4g}; "
              f"other mean {st.mean(rb):.4g} median {st.median(rb):.4g}; ratio of means {st.mean(ra) / st.mean(rb):.2f}")


if __name__ == "__main__":
    main(sys.argv)
