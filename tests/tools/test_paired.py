#!/usr/bin/python3
# SPDX-License-Identifier: MIT
# jobs/paired.py: the paired differences of two synthetic runs are the known ones, an unequilibrated sample is
# left out and named, samples in one run only are ignored, and bad directories exit 2.
import io
import json
import os
import sys
import tempfile
from contextlib import redirect_stdout

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "jobs"))
import paired  # noqa: E402

from checks import check, finish  # noqa: E402


def write(d, k, phi, z22, equilibrated=True, grains=1372, drop=None):
    os.makedirs(os.path.join(d, f"sample-{k:04d}"), exist_ok=True)
    r = {"phi_star": phi, "equilibrated": equilibrated, "steps": 1000 + k, "tau": 100.0,
         "system": {"grains": grains, "species": [{"diameter": 1.0, "count": grains - 49}, {"diameter": 3.0, "count": 49}]},
         "seed": {"collisions_per_grain": 860.0},
         "statistics": {"z_star": 6.06, "z": {"11": 4.1, "22": z22}, "crystal_like_fraction": 0.0}}
    if drop:
        del r["statistics"][drop]
    with open(os.path.join(d, f"sample-{k:04d}", "result.json"), "w") as f:
        json.dump(r, f)


with tempfile.TemporaryDirectory() as tmp:
    base, variant = os.path.join(tmp, "base"), os.path.join(tmp, "variant")
    shifts = [1e-4, 3e-4, 2e-4]
    for k, s in enumerate(shifts):
        write(base, k, 0.70 + 1e-3 * k, 2.5)
        write(variant, k, 0.70 + 1e-3 * k + s, 2.4)
    write(base, 3, 0.71, 2.5)  # in the baseline only
    write(base, 4, 0.71, 2.5)
    write(variant, 4, 0.72, 2.5, equilibrated=False)  # left out of the means
    c = paired.compare(paired.load(base), paired.load(variant))
    rows = {r["quantity"]: r for r in c["rows"]}
    check("the samples in both runs that equilibrated in both", c["samples"] == [0, 1, 2] and c["unequilibrated"] == [4])
    check("mean ΔΦ* = 2e-4 with s.e. 1e-4/√3", abs(rows["Φ*"]["difference"] - 2e-4) < 1e-12
          and abs(rows["Φ*"]["difference_sem"] - 1e-4 / 3 ** 0.5) < 1e-12)
    check("Δz22 = −0.1, with no spread", abs(rows["z22"]["difference"] + 0.1) < 1e-12 and rows["z22"]["difference_sem"] < 1e-12)
    out = io.StringIO()
    with redirect_stdout(out):
        status = paired.main([base, variant, "--json", os.path.join(tmp, "c.json")])
    text = out.getvalue()
    check("main prints the paired table and names the samples left out", status == 0
          and f"3 paired samples (0, 1, 2); left out, not equilibrated in one run: [4]; in {base} only: [3]" in text
          and "| Φ* | 0.701000 | 0.701200 | +0.0002 ± 5.8e-05 | +3.5 |" in text)
    check("the JSON record holds the per-sample differences",
          len(json.load(open(os.path.join(tmp, "c.json")))["rows"][0]["per_sample"]) == 3)
    check("a directory without samples exits 2", paired.main([base, tmp]) == 2)
    one_a, one_b = os.path.join(tmp, "one_a"), os.path.join(tmp, "one_b")
    write(one_a, 0, 0.70, 2.5)
    write(one_b, 0, 0.701, 2.5, drop="z_star")
    c1 = paired.compare(paired.load(one_a), paired.load(one_b))
    row = {r["quantity"]: r for r in c1["rows"]}["Φ*"]
    check("one common sample: the difference, no standard error (None), and z* missing on one side is skipped",
          abs(row["difference"] - 1e-3) < 1e-12 and row["difference_sem"] is None and row["ratio"] is None
          and "z*" in c1["skipped"])
    out = io.StringIO()
    with redirect_stdout(out):
        paired.main([one_a, one_b, "--json", os.path.join(tmp, "one.json")])
    check("…printed with — and named as skipped, and the JSON is strict (null, no NaN)",
          "| +0.001 ± — | — |" in out.getvalue() and "so not compared: z*" in out.getvalue()
          and "NaN" not in open(os.path.join(tmp, "one.json")).read())
    other = os.path.join(tmp, "other")
    write(other, 0, 0.71, 3.3, grains=704)
    check("runs of different systems are refused with exit 2", paired.main([one_a, other]) == 2)
    import shutil
    shutil.copytree(os.path.join(one_a, "sample-0000"), os.path.join(one_a, "sample-0000-bak"))
    check("a folder phistar does not write (sample-0000-bak) is not read as a sample",
          sorted(paired.load(one_a)) == [0])
    with open(os.path.join(one_a, "sample-0000", "result.json")) as f:
        r = json.load(f)
    r["sample"] = 5
    with open(os.path.join(one_a, "sample-0000", "result.json"), "w") as f:
        json.dump(r, f)
    check("a result.json whose sample is not its folder's exits 2", paired.main([one_a, one_b]) == 2)
    shutil.copytree(os.path.join(one_b, "sample-0000"), os.path.join(one_b, "sample-00000"))
    check("two folders of one sample (sample-0000, sample-00000) exit 2", paired.main([one_b, one_b]) == 2)
    flat_a, flat_b = os.path.join(tmp, "flat_a"), os.path.join(tmp, "flat_b")
    for k in range(3):  # the same difference up to round-off: no ratio
        write(flat_a, k, 0.70 + 0.001 * k, 2.5)
        write(flat_b, k, 0.70 + 0.001 * k + 1e-4, 2.5)
    frow = {r["quantity"]: r for r in paired.compare(paired.load(flat_a), paired.load(flat_b))["rows"]}["Φ*"]
    check("differences without spread beyond round-off give no ratio", frow["ratio"] is None
          and abs(frow["difference"] - 1e-4) < 1e-12)
    with open(os.path.join(variant, "sample-0000", "result.json"), "w") as f:
        f.write("{ not json")
    check("an unreadable result.json exits 2", paired.main([base, variant]) == 2)

finish()
