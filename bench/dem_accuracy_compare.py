#!/usr/bin/env python3
"""The study of bench/dem_accuracy.py against an earlier run of it: per knob and setting, the
draft and the wear rate (the mean over bins where there are several) and their deviation from
the knob's finest setting, before and now, and the change of each value, now / before - 1,
with the two runs' errors combined as independent (the bins are settled again by each run's
code, so the packings differ: the change holds the code's effect and a new draw of the noise).

usage: python3 bench/dem_accuracy_compare.py [BEFORE.csv [NOW.csv]]
       (default docs/dem_accuracy_0a9aeca.csv and docs/dem_accuracy.csv; prints a Markdown
       table)
"""
import csv
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DOCS = os.path.join(HERE, "..", "docs")


def load(path):
    """The rows shown in the docs' table: the mean over bins where there is one, keyed by
    (knob, value)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    out = {}
    for r in rows:
        key = (r["knob"], float(r["value"]))
        if r["seed"] == "mean" or key not in out:
            out[key] = r
    return out


def pct(r, col):
    """The deviation from the finest setting, as the docs' table writes it."""
    d, e = 100 * float(r[col + "_dev"]), 100 * float(r[col + "_dev_err"])
    if e == 0:
        return "ref"
    return f"{d:+.0f} ± {e:.0f}" + ("" if abs(d) <= 2 * e else " **")


def change(a, b, col):
    """now / before - 1 of a value, in %, with its error (independent runs)."""
    va, ea = float(a[col + "_N"]), float(a[col + "_err_N"])
    vb, eb = float(b[col + "_N"]), float(b[col + "_err_N"])
    d = vb / va - 1
    e = math.hypot(eb / va, vb * ea / va ** 2)
    return f"{100 * d:+.0f} ± {100 * e:.0f}" + ("" if abs(d) <= 2 * e else " **")


def main():
    before = load(sys.argv[1] if len(sys.argv) > 1 else
                  os.path.join(DOCS, "dem_accuracy_0a9aeca.csv"))
    now = load(sys.argv[2] if len(sys.argv) > 2 else os.path.join(DOCS, "dem_accuracy.csv"))
    print("| knob | value | draft before → now (N) | draft change (%) | draft vs finest, before "
          "→ now (%) | wear rate before → now (N) | wear change (%) | wear vs finest, before "
          "→ now (%) |")
    print("|---|---|---|---|---|---|---|---|")
    for key in before:
        if key not in now:
            continue
        a, b = before[key], now[key]
        knob, v = key
        shown = f"{100 * v:g} %" if knob == "time_step" else f"{v:g}"
        print(f"| {knob} | {shown} | {float(a['draft_N']):.2f} → {float(b['draft_N']):.2f} | "
              f"{change(a, b, 'draft')} | {pct(a, 'draft')} → {pct(b, 'draft')} | "
              f"{float(a['wear_N']):.3f} → {float(b['wear_N']):.3f} | {change(a, b, 'wear')} | "
              f"{pct(a, 'wear')} → {pct(b, 'wear')} |")


if __name__ == "__main__":
    main()
