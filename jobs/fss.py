#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Finite-size scaling of phistar series (docs/protocol.md §5) and the paper's Table 1 and Figure 3.

    /usr/bin/python3 jobs/fss.py OUTDIR... -o REPORT/

Each OUTDIR is a series written by `phistar run` (series.csv and sample-*/result.json). Writes
REPORT/table1.md (every series beside the paper's value, the difference in units of the paper's ΔΦ*/√M, the rise
of Φ* from each fast series to its long-agitation twin beside the paper's, and for each series beyond 3 combined
errors the reason docs/paper/reasons.toml names, or that it records none),
REPORT/table2.md and table3.md (the paper's Tables 2–3 beside ours, jobs/paper_tables.py), REPORT/order.md (the
local crystal-like order and the large grains' clustering per series, beside Φ*), REPORT/summary.md
(how many cells agree), REPORT/fss.json (fits) and REPORT/figure3.png: Φ* against N^−1/2 with ±1 standard deviation, p = 0.5 and 0.7,
the monodisperse values shifted by +0.09, O'Hern's relation (shifted likewise) in green.
Fits per p, over the fast-assembly series (the paper's long-agitation A01 B11 C11 B21 D21 are tabled only):
⟨Φ*⟩(N) = Φ∞ − δ0·N^−α (α free with ≥ 4 sizes when the data determine it — α in (0.05, 3), error below
itself, δ0 > 0 — else fixed at 1/2, said in the output with the rejected free fit) and the
width w(N) = w0·N^−Ω from the standard deviations (≥ 3 sizes). Uses Debian's numpy, scipy and matplotlib.
"""
import argparse
import csv
import datetime
import glob
import json
import math
import os
import re
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.optimize import curve_fit  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_tables  # noqa: E402

# docs/protocol.md §7, Table 1: code → (p, N, M, ⟨Φ*⟩, ΔΦ*)
PAPER = {
    "A00": (0.0, 4000, 5, 0.637, 0.001), "A01": (0.0, 4000, 5, 0.6423, 0.0004),
    "C00": (0.0, 1372, 10, 0.636, 0.0012), "C01": (0.0, 1372, 8, 0.636, 0.001),
    "B10": (0.5, 2916, 5, 0.7041, 3e-4), "B11": (0.5, 2916, 5, 0.7070, 1.1e-4),
    "C10": (0.5, 1372, 10, 0.7034, 6.1e-4), "C11": (0.5, 1372, 10, 0.7061, 7e-4),
    "D10": (0.5, 700, 20, 0.7034, 1e-3), "B20": (0.7, 2916, 5, 0.7164, 1e-3),
    "B21": (0.7, 2916, 3, 0.7207, 4e-4), "C20": (0.7, 1372, 10, 0.7165, 9.6e-4),
    "D20": (0.7, 704, 20, 0.7165, 1.2e-3), "D21": (0.7, 704, 20, 0.7185, 1.05e-3),
    "E20": (0.7, 352, 40, 0.7143, 2e-3),
}
# The paper's long-agitation series: a different protocol (more ordered / denser states), so they are tabled but
# kept out of the N-scaling fits and Figure 3, which are of the fast-assembly limit (docs/protocol.md §2).
LONG_AGITATION = {"A01", "B11", "C11", "B21", "D21"}
# (fast, long) series of one size and composition: the paper's main effect, the rise of Φ* with agitation.
AGITATION_PAIRS = (("A00", "A01"), ("C10", "C11"), ("B10", "B11"), ("D20", "D21"), ("B20", "B21"))
REASONS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "paper", "reasons.toml")
REASON_STATUS = ("measured", "inferred", "open")
EXPERIMENTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "paper", "experiments.md")
OHERN = dict(phi=0.639, delta0=0.12, alpha=0.47)  # monodisperse, O'Hern et al. 2003
MONO_SHIFT = 0.09


def load_series(outdir):
    """One series: job name, N, p, and Φ* of every sample."""
    with open(os.path.join(outdir, "series.csv")) as f:
        rows = [r for r in csv.DictReader(f) if r["sample"] not in ("mean", "std")]
    if not rows:
        raise ValueError(f"{outdir}/series.csv: no sample rows")
    results = sorted(glob.glob(os.path.join(outdir, "sample-*", "result.json")))
    if not results:
        raise ValueError(f"{outdir}: no sample-*/result.json")
    with open(results[0]) as f:
        first = json.load(f)
    species = first["system"]["species"]
    p = species[-1]["volume_fraction"] if len(species) > 1 else 0.0
    phi = np.array([float(r["phi_star"]) for r in rows])
    # Every per-sample statistic series.csv holds (z_ij, z_star, rattler_fraction, F_ij, …), for Tables 2–3.
    columns = {}
    for name in rows[0]:
        try:
            columns[name] = np.array([float(r[name]) for r in rows])
        except (TypeError, ValueError):
            pass
    # The load rule's x0 (result.json only; absent from files written before 2026-12-20).
    # The samples of series.csv's rows, as every other column; result.json of sample k: sample-kkkk/.
    loads, kappas, revisions, segregation = [], set(), set(), []
    for r in rows:
        path = os.path.join(outdir, f"sample-{int(r['sample']):04d}", "result.json")
        try:
            with open(path) as f:
                result = json.load(f)
        except OSError:
            loads = None
            continue
        prov = result.get("provenance", {})
        revisions.add(prov.get("git_revision", "unknown")[:12] + ("+dirty" if prov.get("git_dirty") else ""))
        stages = result.get("stiffness_stages") or []
        if stages:
            kappas.add(stages[-1]["kappa"])
        stats = result.get("statistics", {})
        z, z_random = stats.get("z", {}), stats.get("z_random_mixing", {})
        if "22" in z and z_random.get("22", 0) > 0:
            segregation.append(z["22"] / z_random["22"])
        by_load = stats.get("rattlers_by_load")
        if by_load is None or loads is None:
            loads = None
        else:
            loads.append(by_load["x0"]["1"])
    if loads:
        columns["x0_1_by_load"] = np.array(loads)
    if segregation and len(segregation) == len(rows):
        columns["z22_over_random"] = np.array(segregation)  # compared between series of one N and p (order.md)
    # nominal p: the large count is rounded to an integer, so the realised fraction is off by ~1e−3
    return {"dir": outdir, "job": first["job"], "n": int(first["system"]["grains"]), "p": round(p, 2), "phi": phi,
            "equilibrated": all(r["equilibrated"] == "true" for r in rows), "columns": columns,
            "revisions": revisions or {"unknown"}, "kappas": kappas}


# The paper's n_coll (collisions per grain of the agitation, docs/protocol.md §7).
NCOLL = {"A00": 50, "A01": 5000, "C00": 50, "C01": 80, "B10": 860, "B11": 4400, "C10": 850, "C11": 2200, "D10": 850,
         "B20": 120, "B21": 1650, "C20": 180, "D20": 270, "D21": 850, "E20": 100}


def agitation_rises(phis):
    """[(fast, long, our rise, the paper's, difference / combined error)] for the AGITATION_PAIRS present."""
    out = []
    for fast, long in AGITATION_PAIRS:
        if fast not in phis or long not in phis:
            continue
        var, rise = 0.0, 0.0
        for code, sign in ((fast, -1), (long, +1)):
            x = np.asarray(phis[code])
            ref = PAPER[code]
            rise += sign * float(np.mean(x))
            var += (float(np.var(x, ddof=1)) if len(x) > 1 else 0.0) / len(x) + ref[4] ** 2 / ref[2]
        paper = PAPER[long][3] - PAPER[fast][3]
        out.append((fast, long, rise, paper, (rise - paper) / math.sqrt(var)))
    return out


def anchors(markdown_path):
    """The anchors of the headings of a markdown file, as GitHub makes them (lower case, punctuation dropped,
    spaces to hyphens)."""
    out, fenced = set(), False
    with open(markdown_path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("```"):
                fenced = not fenced
            m = None if fenced else re.match(r"#{1,6}\s+(.*)", line)
            if m:
                out.add(re.sub(r"\s", "-", re.sub(r"[^\w\s-]", "", m.group(1).strip().lower())))
    return out


def load_reasons(path, experiments=EXPERIMENTS):
    """code → {reason, status, experiment}: why a series lies beyond 3 combined errors of the paper (reasons.toml).
    Every entry is checked: a known series code, a non-empty reason, status "measured", "inferred" or "open", and an
    experiment that is the anchor of a heading of docs/paper/experiments.md; anything else is an error naming the
    file, the entry, the key, the value and what is allowed."""
    with open(path, "rb") as f:
        try:
            table = tomllib.load(f)
        except tomllib.TOMLDecodeError as e:
            raise ValueError(f"{path}: {e}") from None
    known = anchors(experiments)
    keys = {"reason", "status", "experiment"}
    out = {}
    for code, entry in table.items():
        where = f"{path}: [{code}]"
        if code not in PAPER:
            raise ValueError(f"{where}: not a series of the paper's Table 1 (allowed: {', '.join(sorted(PAPER))})")
        if not isinstance(entry, dict):
            raise ValueError(f"{where}: must be a table with the keys {', '.join(sorted(keys))}")
        if set(entry) != keys:
            raise ValueError(f"{where}: missing {sorted(keys - set(entry)) or 'none'}, unexpected "
                             f"{sorted(set(entry) - keys) or 'none'}; allowed keys: {', '.join(sorted(keys))}")
        if not isinstance(entry["reason"], str) or not entry["reason"].strip():
            raise ValueError(f"{where}: reason = {entry['reason']!r} ({type(entry['reason']).__name__}); "
                             "allowed: a non-empty string")
        if entry["status"] not in REASON_STATUS:
            raise ValueError(f"{where}: status = {entry['status']!r}; allowed: {', '.join(REASON_STATUS)}")
        if entry["experiment"] not in known:
            raise ValueError(f"{where}: experiment = {entry['experiment']!r} is not the anchor of a heading of "
                             f"{experiments} (allowed: {', '.join(sorted(known))})")
        out[code] = entry
    return out


def fit_phi(n, mean, sem, free_alpha=True):
    """⟨Φ⟩(N) = Φ∞ − δ0 N^−α; returns the parameters and their standard errors (α fixed at 1/2 if not free)."""
    n, mean, sem = map(np.asarray, (n, mean, sem))
    sem = np.where(sem > 0, sem, max(float(np.max(sem)), 1e-6))
    if free_alpha:
        f = lambda x, phi, d0, a: phi - d0 * x ** (-a)  # noqa: E731
        p0 = [float(np.max(mean)) + 0.005, 0.1, 0.5]
    else:
        f = lambda x, phi, d0: phi - d0 * x ** (-0.5)  # noqa: E731
        p0 = [float(np.max(mean)) + 0.005, 0.1]
    popt, pcov = curve_fit(f, n, mean, p0=p0, sigma=sem, absolute_sigma=True, maxfev=20000)
    err = np.sqrt(np.diag(pcov))
    out = {"phi_inf": popt[0], "phi_inf_err": err[0], "delta0": popt[1], "delta0_err": err[1]}
    out.update({"alpha": popt[2], "alpha_err": err[2]} if free_alpha else {"alpha": 0.5, "alpha_err": 0.0, "alpha_fixed": True})
    return out


def well_determined(fit):
    """A free-α fit worth quoting: α in (0.05, 3) and known to better than itself, δ0 > 0."""
    return 0.05 < fit["alpha"] < 3.0 and fit["alpha_err"] < fit["alpha"] and fit["delta0"] > 0


def fit_with_fallback(n, mean, sem):
    """α free with ≥ 4 sizes; when the data cannot fix it (e.g. ⟨Φ*⟩ flat in N) α is fixed at 1/2, and the
    rejected free fit is kept under "free_alpha_rejected" so the report can say why."""
    if len(set(n)) >= 4:
        try:
            free = fit_phi(n, mean, sem, free_alpha=True)
        except RuntimeError:  # curve_fit did not converge
            free = None
        if free is not None and well_determined(free):
            return free
        fixed = fit_phi(n, mean, sem, free_alpha=False)
        fixed["free_alpha_rejected"] = free if free is not None else "no convergence"
        return fixed
    return fit_phi(n, mean, sem, free_alpha=False)


def fit_width(n, width):
    """w(N) = w0 N^−Ω by least squares on log w."""
    x, y = np.log(np.asarray(n, float)), np.log(np.asarray(width, float))
    (slope, intercept), cov = np.polyfit(x, y, 1, cov=True)
    err = np.sqrt(np.diag(cov))
    return {"w0": math.exp(intercept), "w0_rel_err": err[1], "omega": -slope, "omega_err": err[0]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("outdirs", nargs="+", help="series directories written by phistar run")
    ap.add_argument("-o", "--output", required=True, help="report directory")
    ap.add_argument("--reasons", default=REASONS, help="why series lie beyond 3 combined errors (TOML; default "
                    "docs/paper/reasons.toml)")
    ap.add_argument("--experiments", default=EXPERIMENTS, help="the markdown page whose headings the reasons' "
                    "experiment anchors name (default docs/paper/experiments.md)")
    args = ap.parse_args(argv)
    try:
        reasons = load_reasons(args.reasons, args.experiments)
    except (OSError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    series = []
    for d in args.outdirs:
        try:
            series.append(load_series(d))
        except (OSError, ValueError, KeyError) as e:
            print(f"error: {d}: {e}", file=sys.stderr)
            return 2
    jobs = [s["job"] for s in series]
    twice = sorted({j for j in jobs if jobs.count(j) > 1})
    if twice:
        print(f"error: the series {', '.join(twice)} come twice (one folder per series code: compare an experiment "
              "with its baseline by jobs/paired.py)", file=sys.stderr)
        return 2
    os.makedirs(args.output, exist_ok=True)

    counter = paper_tables.Counter()
    beyond = []  # (code, Δ/σc) of the series beyond 3 combined errors
    lines = ["| series | p | N | M | ⟨Φ*⟩ | std | paper ⟨Φ*⟩ ± ΔΦ* | (ours − paper)/(ΔΦ*/√M) | (ours − paper)/σc "
             "| all equilibrated |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for s in sorted(series, key=lambda s: (s["p"], s["n"], s["job"])):
        m, mean = len(s["phi"]), float(np.mean(s["phi"]))
        std = float(np.std(s["phi"], ddof=1)) if m > 1 else 0.0
        ref = PAPER.get(s["job"])
        cmp = ""
        if ref:
            _, _, sc = paper_tables.combined(s["phi"], m, ref[4], ref[2])
            d = (mean - ref[3]) / sc
            counter.add("Table 1, ⟨Φ*⟩ (within 2 / 3 combined errors)", abs(d) <= 2, abs(d) <= 3)
            if abs(d) > 3:
                beyond.append((s["job"], d))
            cmp = f"{ref[3]} ± {ref[4]} | {(mean - ref[3]) / (ref[4] / math.sqrt(m)):+.1f} | {d:+.1f}"
        else:
            cmp = "— | — | —"
        lines.append(f"| {s['job']} | {s['p']} | {s['n']} | {m} | {mean:.5f} | {std:.5f} | {cmp} | {s['equilibrated']} |")

    fast = [s for s in series if s["job"] not in LONG_AGITATION]
    left_out = sorted(s["job"] for s in series if s["job"] in LONG_AGITATION)
    fits = {}
    for p in sorted({s["p"] for s in fast}):
        group = sorted([s for s in fast if s["p"] == p], key=lambda s: s["n"])
        n = [s["n"] for s in group]
        if len(set(n)) < 2:
            continue
        mean = [float(np.mean(s["phi"])) for s in group]
        std = [float(np.std(s["phi"], ddof=1)) if len(s["phi"]) > 1 else 0.0 for s in group]
        sem = [sd / math.sqrt(len(s["phi"])) for sd, s in zip(std, group)]
        fit = {"sizes": n, "phi_fit": fit_with_fallback(n, mean, sem)}
        if len(set(n)) >= 3 and all(w > 0 for w in std):
            fit["width_fit"] = fit_width(n, std)
        fits[str(p)] = fit
    with open(os.path.join(args.output, "fss.json"), "w") as f:
        json.dump(fits, f, indent=2, default=float)
    with open(os.path.join(args.output, "table1.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
        f.write("\nσc = √(s_ours²/M_ours + ΔΦ*²/M_paper), the combined standard error of the two means.\n")
        if left_out:
            f.write(f"\nLong-agitation series, not in the fits nor in Figure 3: {', '.join(left_out)}\n")
        for p, fit in fits.items():
            ph = fit["phi_fit"]
            alpha = "α = 1/2 fixed" if ph.get("alpha_fixed") else f"α = {ph['alpha']:.3f} ± {ph['alpha_err']:.3f}"
            rejected = ph.get("free_alpha_rejected")
            if isinstance(rejected, dict):
                alpha += (f" (the free-α fit is not determined by these sizes: α = {rejected['alpha']:.3g} ± "
                          f"{rejected['alpha_err']:.3g}, Φ∞ = {rejected['phi_inf']:.5f} ± {rejected['phi_inf_err']:.5f})")
            elif rejected:
                alpha += " (the free-α fit did not converge)"
            f.write(f"\np = {p}: Φ∞ = {ph['phi_inf']:.5f} ± {ph['phi_inf_err']:.5f}, δ0 = {ph['delta0']:.4f} ± "
                    f"{ph['delta0_err']:.4f}, {alpha} (sizes {fit['sizes']})\n")
        rises = agitation_rises({s["job"]: s["phi"] for s in series})
        if rises:
            f.write("\n## The rise of Φ* with agitation\n\n| fast → long | n_coll (paper) | ours | paper | "
                    "(ours − paper)/σc |\n|---|---|---|---|---|\n")
            for short_code, long_code, ours, paper, d in rises:
                f.write(f"| {short_code} → {long_code} | {NCOLL[short_code]} → {NCOLL[long_code]} | {ours:+.5f} | "
                        f"{paper:+.5f} | {d:+.1f} |\n")
            f.write("\nΦ*(long) − Φ*(fast) of series of one N and p; σc combines the four means' standard errors.\n")
        # The link from the report's folder to the experiments page, wherever the report is written.
        experiments_link = os.path.relpath(args.experiments, args.output)
        if beyond:
            f.write("\n## Beyond 3 combined errors\n\nThe reason is measured when an experiment on the protocol "
                    "produced it, inferred when the experiments point to it but none tests it, open when none is "
                    "found yet (the entry then says what the experiments ruled out; docs/paper/reasons.toml).\n\n")
            for code, d in beyond:
                r = reasons.get(code)
                text = "no reason recorded in docs/paper/reasons.toml." if not r else (
                    ("no reason found yet; " if r["status"] == "open" else "") + r["reason"].strip()
                    + f" ({r['status']}; [experiments.md]({experiments_link}#{r['experiment']}))")
                f.write(f"- **{code}** ({d:+.2f} σc): {text}\n")

    fig, ax = plt.subplots(figsize=(6.4, 4.8), dpi=100)
    colours = {0.0: "tab:blue", 0.5: "tab:red", 0.7: "tab:purple"}
    for p in sorted({s["p"] for s in fast}):
        group = sorted([s for s in fast if s["p"] == p], key=lambda s: s["n"])
        shift = MONO_SHIFT if p == 0.0 else 0.0
        x = [s["n"] ** -0.5 for s in group]
        y = [float(np.mean(s["phi"])) + shift for s in group]
        e = [float(np.std(s["phi"], ddof=1)) if len(s["phi"]) > 1 else 0.0 for s in group]
        label = f"p = {p}" + (" (+0.09)" if shift else "")
        ax.errorbar(x, y, yerr=e, fmt="o", capsize=3, color=colours.get(p, None), label=label)
        if str(p) in fits:
            ph = fits[str(p)]["phi_fit"]
            nn = np.logspace(np.log10(min(s["n"] for s in group) / 2), 6, 100)
            ax.plot(nn ** -0.5, ph["phi_inf"] - ph["delta0"] * nn ** (-ph["alpha"]) + shift, "--",
                    color=colours.get(p, None), lw=1)
    nn = np.logspace(np.log10(64), 6, 100)
    ax.plot(nn ** -0.5, OHERN["phi"] - OHERN["delta0"] * nn ** (-OHERN["alpha"]) + MONO_SHIFT, color="green",
            label="O'Hern et al. (mono, +0.09)")
    ax.set_xlabel(r"$N^{-1/2}$")
    ax.set_ylabel(r"$\Phi^*$")
    ax.set_xlim(left=0)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.output, "figure3.png"))
    paper_tables.write(series, {code: ref[2] for code, ref in PAPER.items()}, args.output, counter)
    paper_tables.write_order(series, {code: ref[3] for code, ref in PAPER.items()}, args.output)
    revisions = sorted(set().union(*(s["revisions"] for s in series)))
    kappas = sorted(set().union(*(s["kappas"] for s in series)))
    made = (f"Made by jobs/fss.py on {datetime.date.today().isoformat()} from {len(series)} series "
            f"({sum(len(s['phi']) for s in series)} samples) written by phistar {', '.join(revisions)}"
            + (f", stiffness κ = {', '.join(f'{k:g}' for k in kappas)}" if kappas else "") + ".")
    stale = sorted(set(reasons) & set(jobs) - {c for c, _ in beyond})
    if stale:
        print(f"warning: {args.reasons} gives a reason for {', '.join(stale)}, now within 3 combined errors",
              file=sys.stderr)
    by_status = {st: [c for c, _ in beyond if reasons.get(c, {}).get("status", "none") == st]
                 for st in REASON_STATUS + ("none",)}
    note = ("Table 1 beyond 3 combined errors: " + ("none." if not beyond else "; ".join(
        f"{label} {', '.join(by_status[st])}" for st, label in
        (("measured", "a measured reason for"), ("inferred", "an inferred one for"),
         ("open", "an open question (the candidates ruled out listed) for"),
         ("none", "no reason recorded in docs/paper/reasons.toml for"))
        if by_status[st]) + " (table1.md says which)."))
    paper_tables.write_summary(args.output, counter, made, note)
    print(f"wrote {args.output}/table1.md, table2.md, table3.md, order.md, summary.md, fss.json, figure3.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
