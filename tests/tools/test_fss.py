#!/usr/bin/python3
# SPDX-License-Identifier: MIT
# jobs/fss.py: the fits recover known parameters from synthetic noisy data, and the report (table, fits,
# Figure 3 PNG of the requested size) is written from series directories laid out as `phistar run` writes them.
import io
import json
import os
import sys
import tempfile
from contextlib import redirect_stderr

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "jobs"))
import fss  # noqa: E402
import paper_tables  # noqa: E402

from checks import check, finish  # noqa: E402


rng = np.random.default_rng(1)
n = np.array([300, 700, 1400, 3000, 10000, 30000])
truth = dict(phi_inf=0.705, delta0=0.12, alpha=0.5)
sem = np.full(n.size, 2e-4)
mean = truth["phi_inf"] - truth["delta0"] * n ** -truth["alpha"] + rng.normal(0, 2e-4, n.size)
fit = fss.fit_phi(n, mean, sem)
for k in ("phi_inf", "delta0", "alpha"):
    check(f"fit recovers {k} = {truth[k]} (got {fit[k]:.4f} ± {fit[k + '_err']:.4f})",
          abs(fit[k] - truth[k]) < 3 * fit[k + "_err"] + 1e-12 and fit[k + "_err"] > 0)
fixed = fss.fit_phi(n, mean, sem, free_alpha=False)
check("fixed-α fit recovers Φ∞", abs(fixed["phi_inf"] - truth["phi_inf"]) < 3 * fixed["phi_inf_err"])
w = 0.16 * n ** -0.55 * np.exp(rng.normal(0, 0.03, n.size))
wf = fss.fit_width(n, w)
check(f"width fit recovers Ω = 0.55 (got {wf['omega']:.3f} ± {wf['omega_err']:.3f})", abs(wf["omega"] - 0.55) < 3 * wf["omega_err"])

with tempfile.TemporaryDirectory() as tmp:
    dirs = []
    for job, p, N, phis in [("E20", 0.7, 352, [0.712, 0.716, 0.714]), ("D20", 0.7, 704, [0.716, 0.7155]),
                            ("C20", 0.7, 1372, [0.7168, 0.7162]), ("C00", 0.0, 1372, [0.635, 0.637]),
                            ("D21", 0.7, 704, [0.7185, 0.719]),  # long agitation: tabled, not fitted
                            ("A01", 0.0, 4000, [0.6490, 0.6495]),  # beyond 3 σc, with a reason in the file below
                            ("B10", 0.5, 2916, [0.7000, 0.7005])]:  # beyond 3 σc, with none
        d = os.path.join(tmp, job)
        for k in range(len(phis)):
            os.makedirs(os.path.join(d, f"sample-{k:04d}"))
        # D20 also carries the network statistics, each sample at the paper's Tables 2–3 value ± a little
        # (z11 at +10 σ_paper instead: one cell that must be counted as off).
        t2, t3 = paper_tables.TABLE2["D20"], paper_tables.TABLE3["D20"]
        stats = {"z_11": t2[0][0] + 10 * t2[0][1], "z_12": t2[1][0], "z_21": t2[2][0], "z_22": t2[3][0],
                 "z_star": t2[4], "x0_1": t2[5] / 100, "F_11": t3[0], "F_12": t3[1], "F_22": t3[2],
                 "F_rms_over_mean_11": t3[3], "F_rms_over_mean_12": t3[4], "F_rms_over_mean_22": t3[5],
                 "q6": 0.02, "crystal_like_fraction": 0.001}
        names = list(stats) if job == "D20" else []
        with open(os.path.join(d, "series.csv"), "w") as f:
            f.write(",".join(["sample", "equilibrated", "phi_star"] + names) + "\n")
            for k, v in enumerate(phis):
                f.write(",".join([str(k), "true", str(v)] + [str(stats[c] * (1 + 1e-4 * (-1) ** k)) for c in names]) + "\n")
            f.write(f"mean,,{np.mean(phis)}\nstd,,{np.std(phis, ddof=1)}\n")
        species = [{"diameter": 1.0, "count": N, "volume_fraction": 1.0 - p}]
        if p > 0:
            species.append({"diameter": 3.0, "count": 1, "volume_fraction": p})
        with open(os.path.join(d, "sample-0000", "result.json"), "w") as f:
            result = {"job": job, "system": {"grains": N, "species": species}}
            if job == "D20":  # the load rule's x0, read from each sample's result.json
                result["statistics"] = {"rattlers_by_load": {"grains": 90, "x0": {"1": 0.1375, "2": 0.0}},
                                        "z": {"22": 3.5}, "z_random_mixing": {"22": 2.5}}
            json.dump(result, f)
        for k in range(1, len(phis)):
            if job == "D20":  # a spread in z22 / random mixing: 1.4 and 1.2 (sample 0), std √0.02
                result["statistics"]["z"]["22"] = 3.0
            with open(os.path.join(d, f"sample-{k:04d}", "result.json"), "w") as f:
                json.dump(result, f)
        dirs.append(d)
    report = os.path.join(tmp, "report")
    reasons = os.path.join(tmp, "reasons.toml")
    experiments = os.path.join(tmp, "experiments.md")
    with open(experiments, "w") as f:
        f.write("# Experiments\n\n## A01: the order, along the growth\n")
    with open(reasons, "w") as f:
        f.write('[A01]\nreason = "a parent fluid equilibrated deeper"\nstatus = "inferred"\n'
                'experiment = "a01-the-order-along-the-growth"\n')
    with_reasons = ["-o", report, "--reasons", reasons, "--experiments", experiments]
    check("fss.py exits 0", fss.main(dirs + with_reasons) == 0)
    table = open(os.path.join(report, "table1.md")).read()
    check("table lists every series with the paper's value", all(j in table for j in ("E20", "D20", "C20", "C00")) and "0.7143 ± 0.002" in table)
    fits = json.load(open(os.path.join(report, "fss.json")))
    check("a fit for p = 0.7 (3 sizes, α fixed)", "0.7" in fits and fits["0.7"]["phi_fit"].get("alpha_fixed") is True)
    check("the long-agitation D21 is tabled but not fitted", "| D21 |" in table and fits["0.7"]["sizes"] == [352, 704, 1372]
          and "not in the fits" in table)
    table2 = open(os.path.join(report, "table2.md")).read()
    check("Table 2 holds D20 beside the paper, z11 at +10 paper σ shown far off", "| D20 | 2 |" in table2
          and "(2.62 ± 0.07)" in table2 and "[+44.7]" in table2)  # 0.7 / (0.07 / √20)
    check("Table 2: the paper's x0 beside ours (the small grains' fraction), and x0 by load",
          "| 14.7 (14.7) [+0.0] | 13.8 |" in table2)
    table3 = open(os.path.join(report, "table3.md")).read()
    check("Table 3 holds D20's forces at the paper's values", "| D20 |" in table3 and "5.08 (5.08) [+0.0 %]" in table3)
    var = np.var([0.716, 0.7155], ddof=1) / 2 + 0.0012 ** 2 / 20 + np.var([0.7185, 0.719], ddof=1) / 2 + 0.00105 ** 2 / 20
    check("table1.md: the rise with agitation D20 → D21 beside the paper's, in combined errors",
          f"| D20 → D21 | 270 → 850 | +0.00300 | +0.00200 | {0.001 / np.sqrt(var):+.1f} |" in table
          and "B10 → B11" not in table)
    order = open(os.path.join(report, "order.md")).read()
    check("order.md: D20's Q6, crystal-like fraction (mean, max) and z22 over random mixing; no row without them",
          "| D20 | 0.7 | 704 | 2 | 0.71575 (0.7165) | 0.0200 | 0.10 (0.10) | 1.300 ± 0.141 |" in order
          and "| E20 |" not in order)
    summary = open(os.path.join(report, "summary.md")).read()
    check("summary: 3 of D20's 4 z_ij within 2 combined errors, z*, x0 and every force within target",
          "| Table 2, z_ij (within 2 / 3 combined errors) | 4 | 3 | 3 |" in summary
          and "| Table 2, z* (within 0.05) | 1 | 1 | 1 |" in summary and "| Table 3, F_ij (within 5 %) | 3 | 3 | 3 |" in summary)
    check("summary names what it was made from", summary.startswith("Made by jobs/fss.py on ")
          and "from 7 series (15 samples) written by phistar unknown." in summary)
    check("summary counts Table 1's cells", "| Table 1, ⟨Φ*⟩ (within 2 / 3 combined errors) | 7 | 4 | 5 |" in summary)
    check("table1.md states the reason of the series beyond 3 σc, or that there is none",
          "- **A01** (+" in table and "a parent fluid equilibrated deeper (inferred; [experiments.md](../experiments.md#a01-the-order-along-the-growth))"
          in table and "- **B10** (-" in table and "no reason recorded in docs/paper/reasons.toml." in table)
    check("summary says which series beyond 3 σc have which kind of reason",
          "Table 1 beyond 3 combined errors: an inferred one for A01; no reason recorded in docs/paper/reasons.toml for B10 "
          "(table1.md says which)." in summary)
    good = 'experiment = "a01-the-order-along-the-growth"\n'
    for bad, why, says in [
            ('[X99]\nreason = "r"\nstatus = "measured"\n' + good, "an unknown series", ["[X99]", "allowed: A00"]),
            ('[A01]\nreason = "r"\nstatus = "guessed"\n' + good, "a status not allowed",
             ["[A01]", "status = 'guessed'", "allowed: measured, inferred, open"]),
            ('[A01]\nreason = "r"\nstatus = 3\n' + good, "a status not a string", ["status = 3"]),
            ('[A01]\nreason = ""\nstatus = "measured"\n' + good, "an empty reason", ["reason = ''", "non-empty"]),
            ('[A01]\nreason = "r"\nstatus = "measured"\n', "a missing key", ["missing ['experiment']"]),
            ('[A01]\nreason = "r"\nstatus = "measured"\nsource = "x"\n' + good, "an extra key",
             ["unexpected ['source']"]),
            ('A01 = "r"\n', "an entry that is not a table", ["[A01]: must be a table"]),
            ('[A01]\nreason = "r"\nstatus = "measured"\nexperiment = "a01-x"\n', "an anchor of no heading",
             ["experiment = 'a01-x'", "a01-the-order-along-the-growth"]),
            ('[A01\n', "a TOML syntax error", ["reasons.toml"])]:
        with open(reasons, "w") as f:
            f.write(bad)
        err = io.StringIO()
        with redirect_stderr(err):
            status = fss.main(dirs + with_reasons)
        check(f"a reasons file with {why} exits 2, naming the file and {says}", status == 2
              and reasons in err.getvalue() and all(x in err.getvalue() for x in says))
    check("the same series code twice exits 2", fss.main(dirs + [dirs[0]] + with_reasons) == 2)
    with open(reasons, "w") as f:  # D20 lies within 3 σc: its reason is stale, and said to be
        f.write('[D20]\nreason = "r"\nstatus = "open"\n' + good)
    err = io.StringIO()
    with redirect_stderr(err):
        status = fss.main(dirs + with_reasons)
    check("a reason for a series now within 3 σc is warned of", status == 0
          and "gives a reason for D20, now within 3 combined errors" in err.getvalue())
    shipped = fss.load_reasons(fss.REASONS)  # raises on a bad entry or an anchor missing from experiments.md
    check("the shipped docs/paper/reasons.toml is valid against docs/paper/experiments.md", "A01" in shipped)
    png = os.path.join(report, "figure3.png")
    with open(png, "rb") as f:
        head = f.read(24)
    width, height = int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")
    check(f"figure3.png is a 640×480 PNG (got {width}×{height})", head[:8] == b"\x89PNG\r\n\x1a\n" and (width, height) == (640, 480))
    check("a missing series.csv exits 2", fss.main([tmp, "-o", report]) == 2)
# One size: the paper gives z* and x0 for A00 alone; Table 2 compares those two and counts them.
with tempfile.TemporaryDirectory() as tmp:
    counter = paper_tables.Counter()
    a00 = {"job": "A00", "p": 0.0, "n": 4000, "phi": np.array([0.637, 0.6372]),
           "columns": {"z_star": np.array([6.06, 6.07]), "x0_1": np.array([0.014, 0.016])}}
    paper_tables.write([a00], {"A00": 5}, tmp, counter)
    t2 = open(os.path.join(tmp, "table2.md")).read()
    check("Table 2: A00's z* and x0 beside the paper's text (6.074, 1.3 %), no z_ij",
          "| A00 | 2 | — | — | — | — | 6.065 (6.074) [-0.009] | 1.5 (1.3) [+0.2] | — |" in t2
          and counter.cells["Table 2, z* (within 0.05)"] == [1, 1, 1]
          and counter.cells["Table 2, x0 (within 1.5 points)"] == [1, 1, 1])
# ⟨Φ*⟩ flat beyond the smallest size: the free-α fit runs away; the report must fall back to α = 1/2 and say so.
flat_n = [352, 704, 1372, 2916]
flat = fss.fit_with_fallback(flat_n, [0.7152, 0.71675, 0.71618, 0.71656], [3.7e-4, 3.0e-4, 3.9e-4, 9.5e-4])
check("a flat series falls back to α = 1/2 and keeps the rejected free fit", flat.get("alpha_fixed") is True
      and "free_alpha_rejected" in flat)
good = fss.fit_with_fallback(n, mean, sem)
check("a well-determined series keeps α free", not good.get("alpha_fixed") and abs(good["alpha"] - 0.5) < 0.15)

finish()
