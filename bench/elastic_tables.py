#!/usr/bin/env python3
"""Markdown tables for docs/elastic.md from the elastic bench's CSV files (what
bench/elastic_accuracy.sh wrote), so the page's figures can be refreshed from a run:

usage: elastic_tables.py docs/elastic_accuracy.csv [docs/elastic_peer_ccx.csv]
"""
import csv
import sys


def load(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def pct(x):
    return f"{100 * float(x):+.2f} %".replace("-", "−")


def sec(x):
    x = float(x)
    return f"{x:.3g} s"


def mb(kb):
    return f"{float(kb) / 1024:.0f} MB"


def mnum(x, scale=1e6, digits=3):
    return f"{float(x) / scale:.{digits}f}".replace("-", "−")


def pick(rows, case, order=None, ks=None):
    out = [r for r in rows if r["case"] == case and (order is None or r["order"] == str(order))]
    if ks is not None:
        out = [r for r in out if int(r["k"]) in ks]
    return out


def le10_table(rows, case, title, sel):
    print(f"{title}\n")
    print("| order | k | equations | nnz(L) | σ_yy(D) MPa | error | analyse | factor | solve | "
          "first step | peak memory |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for order, ks in sel:
        for r in pick(rows, case, order, ks):
            print(f"| P{order} | {r['k']} | {r['dofs']} | {float(r['nnz_L']) / 1e6:.1f} M | "
                  f"{mnum(r['value'])} | {pct(r['err1'])} | {sec(r['analyse_s'])} | "
                  f"{sec(r['factor_s'])} | {sec(r['solve_s'])} | {sec(r['first_step_s'])} | "
                  f"{mb(r['maxrss_kB'])} |")
    print()


def chisel_table(rows, case):
    sel = pick(rows, case)
    if not sel:
        return
    print(f"Chisel study ({case}; errors against the reference of docs/elastic_accuracy.log):\n")
    print("| order | k | equations | nnz(L) | tip displacement | error | error of von Mises at "
          "the probe | first step | re-solve | peak memory |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in sel:
        print(f"| P{r['order']} | {r['k']} | {r['dofs']} | {float(r['nnz_L']) / 1e6:.1f} M | "
              f"{float(r['value']) * 1e3:.4f} mm | {pct(r['err1'])} | {pct(r['err2'])} | "
              f"{sec(r['first_step_s'])} | {sec(r['resolve_s'])} | {mb(r['maxrss_kB'])} |")
    print()


def resolve(rows):
    print("Re-solve with a new load (factor reused), largest runs per case:\n")
    print("| case | order | k | factor | solve | solve / factor | whole second step | "
          "second step / first |")
    print("|---|---|---|---|---|---|---|---|")
    for case in ("le10", "le10_graded", "le1", "chisel"):
        sel = pick(rows, case, 2)
        if not sel:
            continue
        r = max(sel, key=lambda q: int(q["dofs"]))
        f, s, rs, fs = (float(r[k]) for k in ("factor_s", "solve_s", "resolve_s",
                                              "first_step_s"))
        print(f"| {case} | P2 | {r['k']} | {sec(f)} | {sec(s)} | {100 * s / f:.1f} % | "
              f"{sec(rs)} | {100 * rs / fs:.1f} % |")
    print()


def ordering(rows):
    amd = {r["k"]: r for r in pick(rows, "le10_amd", 2)}
    met = {r["k"]: r for r in pick(rows, "le10", 2)}
    print("METIS against AMD (LE10 P2):\n")
    print("| k | nnz(L) METIS / AMD | analyse METIS / AMD | factor METIS / AMD | "
          "first step METIS / AMD |")
    print("|---|---|---|---|---|")
    for k in sorted(amd, key=int):
        if k not in met:
            continue
        a, m = amd[k], met[k]
        print(f"| {k} | {float(m['nnz_L']) / 1e6:.2f} M / {float(a['nnz_L']) / 1e6:.2f} M | "
              f"{sec(m['analyse_s'])} / {sec(a['analyse_s'])} | "
              f"{sec(m['factor_s'])} / {sec(a['factor_s'])} | "
              f"{sec(m['first_step_s'])} / {sec(a['first_step_s'])} |")
    print()


def peer(rows, path):
    ccx = load(path)
    met = {r["k"]: r for r in pick(rows, "le10", 2)}
    print("Peer (CalculiX ccx, same meshes):\n")
    print("| k | equations | ccx σ_yy(D) | elastic σ_yy(D) | ccx process | elastic process | "
          "ratio | elastic first step |")
    print("|---|---|---|---|---|---|---|---|")
    for c in ccx:
        m = met.get(c["k"])
        if not m or "ratio" not in c:
            continue
        print(f"| {c['k']} | {m['dofs']} | {mnum(c['ccx_syy_D'])} ({pct(c['ccx_err'])}) | "
              f"{mnum(m['value'])} ({pct(m['err1'])}) | {sec(c['ccx_wall_s'])} | "
              f"{sec(c['elastic_process_s'])} | {float(c['ratio']):.2f} | "
              f"{sec(c['elastic_first_step_s'])} |")
    print()


def main():
    rows = load(sys.argv[1])
    le10_table(rows, "le10", "NAFEMS LE10, uniform cells (2k × 3k × 2k):",
               [(2, {2, 4, 6}), (1, {8, 11})])
    le10_table(rows, "le10_graded", "NAFEMS LE10, cells graded towards D (s^1.5):",
               [(2, {1, 2, 3, 4, 6}), (1, {8, 11})])
    chisel_table(rows, "chisel")
    chisel_table(rows, "chisel_file")
    resolve(rows)
    ordering(rows)
    if len(sys.argv) > 2:
        peer(rows, sys.argv[2])


if __name__ == "__main__":
    main()
