#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The paper's Tables 2 and 3 (docs/protocol.md §7) beside phistar's series, for jobs/fss.py.

table2.md: z11 z12 z21 z22 (mean ± std over the samples), z* and x0 (the rattler fraction); table3.md: the mean
forces F_ij (P d²) and their reduced widths, compared with phistar's rms/mean (docs/protocol.md §4 says why).
Where the paper gives a spread (the z_ij), the difference is in units of the combined standard error
√(s_ours²/M_ours + s_paper²/M_paper), M_paper from Table 1; elsewhere it is the plain difference, held against
the issue's targets: z* within 0.05, x0 within 1.5 points, F_ij within 5 %. summary.md counts the cells.
"""
import math

import numpy as np

# code → ((z11, ±), (z12, ±), (z21, ±), (z22, ±), z*, x0 in %)
TABLE2 = {
    "B10": ((4.11, 0.03), (0.877, 0.003), (23.7, 0.8), (2.34, 0.05), 6.068, 5.6),
    "B11": ((4.08, 0.04), (0.876, 0.014), (23.7, 0.1), (2.48, 0.1), 6.064, 6.1),
    "C10": ((4.08, 0.06), (0.890, 0.018), (24.0, 0.5), (2.24, 0.19), 6.061, 5.7),
    "C11": ((4.12, 0.04), (0.885, 0.023), (23.9, 0.6), (2.47, 0.12), 6.089, 5.4),
    "D10": ((4.09, 0.05), (0.884, 0.026), (23.9, 0.7), (2.30, 0.3), 6.058, 5.5),
    "B20": ((2.76, 0.05), (1.35, 0.015), (15.6, 0.2), (3.33, 0.05), 6.055, 13.6),
    "B21": ((2.65, 0.05), (1.33, 0.02), (15.3, 0.2), (3.73, 0.13), 6.053, 15.7),
    "C20": ((2.74, 0.04), (1.37, 0.02), (15.9, 0.2), (3.44, 0.10), 6.079, 13.6),
    "D20": ((2.62, 0.07), (1.38, 0.04), (15.9, 0.5), (3.48, 0.25), 6.045, 14.7),
    "D21": ((2.66, 0.11), (1.37, 0.04), (15.9, 0.4), (3.53, 0.23), 6.049, 14.4),
    "E20": ((2.70, 0.15), (1.36, 0.06), (16.0, 0.7), (3.37, 0.32), 6.043, 14.0),
}
# One size: the paper's text gives z* and x0 for A00 only (docs/protocol.md §7).
TABLE2_ONE_SIZE = {"A00": (6.074, 1.3)}
# code → (F11, F12, F22, W11, W12, W22)
TABLE3 = {
    "B10": (0.827, 1.24, 4.47, 1.32, 1.36, 1.14), "B11": (0.780, 1.24, 4.88, 1.36, 1.41, 1.15),
    "C10": (0.823, 1.25, 4.51, 1.33, 1.38, 1.17), "C11": (0.796, 1.21, 4.80, 1.34, 1.40, 1.15),
    "D10": (0.829, 1.24, 4.51, 1.33, 1.36, 1.15), "B20": (0.960, 1.43, 4.93, 1.45, 1.51, 1.18),
    "B21": (0.800, 1.30, 5.70, 1.55, 1.62, 1.19), "C20": (0.951, 1.41, 4.81, 1.44, 1.49, 1.19),
    "D20": (0.931, 1.38, 5.08, 1.45, 1.52, 1.17), "D21": (0.901, 1.36, 5.18, 1.45, 1.52, 1.18),
    "E20": (0.953, 1.39, 5.04, 1.44, 1.49, 1.18),
}
TARGETS = {"z_star": 0.05, "x0_points": 1.5, "force_relative": 0.05}
PAIRS = ("11", "12", "21", "22")


def combined(ours, m_ours, s_paper, m_paper):
    """(ours mean, ours std, difference / combined standard error) for the samples `ours`."""
    mean = float(np.mean(ours))
    std = float(np.std(ours, ddof=1)) if len(ours) > 1 else 0.0
    return mean, std, math.sqrt(std ** 2 / m_ours + s_paper ** 2 / m_paper)


class Counter:
    """Cells compared: within 2 and 3 combined errors, or within a target."""

    def __init__(self):
        self.cells = {}

    def add(self, table, ok2, ok3=None):
        c = self.cells.setdefault(table, [0, 0, 0])
        c[0] += 1
        c[1] += bool(ok2)
        c[2] += bool(ok2 if ok3 is None else ok3)


def write(series, paper_m, output, counter):
    """Writes table2.md and table3.md for the series (fss.load_series dicts with their per-sample columns)."""
    t2 = ["| series | M | " + " | ".join(f"z{ij} (paper) [Δ/σc]" for ij in PAIRS)
          + " | z* (paper) | x0 % (paper) | x0 % by load |", "|---|---|" + "---|" * 7]
    t3 = ["| series | " + " | ".join(f"F{ij} (paper)" for ij in ("11", "12", "22")) + " | "
          + " | ".join(f"rms/mean {ij} (paper)" for ij in ("11", "12", "22")) + " |", "|---|" + "---|" * 6]
    for s in sorted(series, key=lambda s: (s["p"], s["n"], s["job"])):
        cols, m = s.get("columns", {}), len(s["phi"])
        if (s["job"] in TABLE2 and "z_11" in cols) or (s["job"] in TABLE2_ONE_SIZE and "z_star" in cols):
            cells = []
            if s["job"] in TABLE2:
                ref = TABLE2[s["job"]]
                zs_ref, x0_ref = ref[4], ref[5]
                for k, ij in enumerate(PAIRS):
                    mean, std, sc = combined(cols[f"z_{ij}"], m, ref[k][1], paper_m[s["job"]])
                    d = (mean - ref[k][0]) / sc if sc > 0 else float("inf")
                    counter.add("Table 2, z_ij (within 2 / 3 combined errors)", abs(d) <= 2, abs(d) <= 3)
                    cells.append(f"{mean:.3g} ± {std:.2g} ({ref[k][0]} ± {ref[k][1]}) [{d:+.1f}]")
            else:  # one size: the paper's text gives z* and x0 only
                zs_ref, x0_ref = TABLE2_ONE_SIZE[s["job"]]
                cells = ["—"] * len(PAIRS)
            zs = float(np.mean(cols["z_star"]))
            # The paper's x0: the fraction of the small grains that carry no force (its large ones all do).
            x0 = 100 * float(np.mean(cols["x0_1"]))
            counter.add(f"Table 2, z* (within {TARGETS['z_star']})", abs(zs - zs_ref) <= TARGETS["z_star"])
            counter.add(f"Table 2, x0 (within {TARGETS['x0_points']} points)", abs(x0 - x0_ref) <= TARGETS["x0_points"])
            cells.append(f"{zs:.3f} ({zs_ref}) [{zs - zs_ref:+.3f}]")
            cells.append(f"{x0:.1f} ({x0_ref}) [{x0 - x0_ref:+.1f}]")
            # The rattler fraction by the load rule (docs/protocol.md §4), not counted in the summary.
            loads = cols.get("x0_1_by_load")
            cells.append("—" if loads is None else f"{100 * float(np.mean(loads)):.1f}")
            t2.append(f"| {s['job']} | {m} | " + " | ".join(cells) + " |")
        if s["job"] in TABLE3 and "F_11" in cols:
            ref = TABLE3[s["job"]]
            names = ["F_11", "F_12", "F_22", "F_rms_over_mean_11", "F_rms_over_mean_12", "F_rms_over_mean_22"]
            cells = []
            for k, name in enumerate(names):
                mean = float(np.mean(cols[name]))
                rel = mean / ref[k] - 1.0
                if k < 3:
                    counter.add(f"Table 3, F_ij (within {100 * TARGETS['force_relative']:.0f} %)",
                                abs(rel) <= TARGETS["force_relative"])
                else:
                    counter.add(f"Table 3, widths (within {100 * TARGETS['force_relative']:.0f} %)",
                                abs(rel) <= TARGETS["force_relative"])
                cells.append(f"{mean:.3g} ({ref[k]}) [{100 * rel:+.1f} %]")
            t3.append(f"| {s['job']} | " + " | ".join(cells) + " |")
    with open(f"{output}/table2.md", "w") as f:
        f.write("\n".join(t2) + "\n\n[Δ/σc]: (ours − paper) / √(s_ours²/M_ours + s_paper²/M_paper) for the z_ij; "
                "the difference itself for z* and x0 (for one size the paper gives them for A00 only). x0 is the fraction of "
                "the small grains that are "
                "rattlers by the 4-core rule; x0 by load, by the rule of grains whose every contact carries "
                "< 1e-3 P d² (docs/protocol.md §4).\n")
    with open(f"{output}/table3.md", "w") as f:
        f.write("\n".join(t3) + "\n\nIn brackets: ours / paper − 1. The paper's widths are compared with rms/mean "
                "(docs/protocol.md §4).\n")


def write_order(series, paper_phi, output):
    """order.md: per series, the crystal-like fraction and Q6 (docs/protocol.md §4), and for mixtures z22 over its
    value at random mixing, beside Φ*: the paper finds long agitation brings "embryonic" order (one size) and
    the first signs of segregation (mixtures) with a higher Φ*."""
    lines = ["| series | p | N | M | ⟨Φ*⟩ (paper) | Q6 | crystal-like grains % (max) | z22 / random mixing |",
             "|---|---|---|---|---|---|---|---|"]
    for s in sorted(series, key=lambda s: (s["p"], s["job"])):
        cols = s.get("columns", {})
        if "q6" not in cols or "crystal_like_fraction" not in cols:
            continue
        ref = paper_phi.get(s["job"])
        crystal = 100 * cols["crystal_like_fraction"]
        seg = cols.get("z22_over_random")
        lines.append(f"| {s['job']} | {s['p']} | {s['n']} | {len(s['phi'])} | {float(np.mean(s['phi'])):.5f} "
                     f"({ref if ref is not None else '—'}) | {float(np.mean(cols['q6'])):.4f} | "
                     f"{float(np.mean(crystal)):.2f} ({float(np.max(crystal)):.2f}) | "
                     + ("—" if seg is None else f"{float(np.mean(seg)):.3f}"
                        + (f" ± {float(np.std(seg, ddof=1)):.3f}" if len(seg) > 1 else ""))
                     + " |")
    with open(f"{output}/order.md", "w") as f:
        f.write("\n".join(lines) + "\n\nMeans over the samples (± their standard deviation). Crystal-like grains: ≥ 8 "
                "bonds whose q6 vectors correlate above 0.7 (docs/protocol.md §4); Q6: the global bond order. "
                "z22 / random mixing: the large–large contacts per large grain over their number if the contacts' "
                "ends were paired at random (z_random_mixing, docs/output-format.md). Geometry keeps it well below "
                "1 in any mixed packing (a large grain's surface is mostly taken by small ones), so compare it "
                "between series of one N and p: a rise from a fast series to its long-agitation twin is the "
                "large grains gathering, the paper's first sign of segregation.\n")


def write_summary(output, counter, made="", note=""):
    lines = ([made, ""] if made else []) + [
        "| cells | compared | within 2 combined errors (or the target) | within 3 |", "|---|---|---|---|"]
    for name, (n, ok2, ok3) in counter.cells.items():
        lines.append(f"| {name} | {n} | {ok2} | {ok3} |")
    if note:
        lines += ["", note]
    with open(f"{output}/summary.md", "w") as f:
        f.write("\n".join(lines) + "\n")
