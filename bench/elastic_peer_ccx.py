#!/usr/bin/env python3
"""NAFEMS LE10 with CalculiX (ccx, Debian's calculix-ccx) on the very meshes the elastic bench
used (dumped by bench/elastic_accuracy.c with ELASTIC_DUMP_DIR): C3D10 elements, the same
constraints and pressure; prints sigma_yy at D (extrapolated, averaged nodal stress from the
.frd file) and the wall time of the ccx run, CSV on stdout.  Given the elastic bench's
executable too, each mesh is solved REPS times (ELASTIC_PEER_REPS, default 3) by ccx and by the
elastic effect in turn (a whole process each: `EXE --le10-once K`, mesh generation, plugin
loading, setup, first step), and the medians and their ratio are reported, so that the load of
a shared machine hits both alike.

usage: elastic_peer_ccx.py DUMP_DIR [ELASTIC_BENCH_EXE]
"""
import glob
import statistics
import os
import re
import subprocess
import sys
import tempfile
import time

# ccx faces of a tetrahedron (1-based corner numbers): face k is FACES[k - 1]
FACES = [(0, 1, 2), (0, 3, 1), (1, 3, 2), (2, 3, 0)]
EDGE_MID = {(0, 1): 4, (1, 2): 5, (0, 2): 6, (0, 3): 7, (1, 3): 8, (2, 3): 9}


def read_dump(path):
    with open(path) as f:
        nn, nt, nf, npt = map(int, f.readline().split())
        xyz = [tuple(map(float, f.readline().split())) for _ in range(nn)]
        tets = [tuple(map(int, f.readline().split())) for _ in range(nt)]
        tris = []
        for _ in range(nf):
            a, b, c, r = f.readline().split()
            tris.append((int(a), int(b), int(c), r))
    return xyz, tets, tris


def face_nodes(tet, lf):
    """The 6 nodes of local face lf of a 10-node tet."""
    c = FACES[lf]
    out = [tet[i] for i in c]
    for i in range(3):
        a, b = sorted((c[i], c[(i + 1) % 3]))
        out.append(tet[EDGE_MID[(a, b)]])
    return out


def write_inp(path, xyz, tets, tris):
    owner = {}
    for e, t in enumerate(tets):
        for lf, c in enumerate(FACES):
            owner[frozenset(t[i] for i in c)] = (e, lf)
    sets = {"OUTER": set(), "OUTERMID": set(), "YMIN": set(), "YMAX": set()}
    loads = []
    for a, b, c, r in tris:
        e, lf = owner[frozenset((a, b, c))]
        nodes = face_nodes(tets[e], lf)
        if r == "xmax":
            sets["OUTER"].update(nodes)
            sets["OUTERMID"].update(n for n in nodes if abs(xyz[n][2]) < 1e-9)
        elif r == "ymin":
            sets["YMIN"].update(nodes)
        elif r == "ymax":
            sets["YMAX"].update(nodes)
        elif r == "zmax":
            loads.append((e, lf))
    d = min(range(len(xyz)), key=lambda v: (xyz[v][0] - 2) ** 2 + xyz[v][1] ** 2 +
            (xyz[v][2] - 0.3) ** 2)
    with open(path, "w") as f:
        f.write("*HEADING\nNAFEMS LE10\n*NODE\n")
        for v, (x, y, z) in enumerate(xyz):
            f.write(f"{v + 1},{x:.12e},{y:.12e},{z:.12e}\n")
        f.write("*ELEMENT,TYPE=C3D10,ELSET=EALL\n")
        for e, t in enumerate(tets):
            f.write(f"{e + 1}," + ",".join(str(n + 1) for n in t) + "\n")
        for name, nodes in sets.items():
            f.write(f"*NSET,NSET={name}\n")
            ns = sorted(nodes)
            for i in range(0, len(ns), 10):
                f.write(",".join(str(n + 1) for n in ns[i:i + 10]) + "\n")
        f.write(f"*NSET,NSET=ND\n{d + 1}\n")
        f.write("*BOUNDARY\nOUTER,1,2\nOUTERMID,3,3\nYMIN,2,2\nYMAX,1,1\n")
        f.write("*MATERIAL,NAME=STEEL\n*ELASTIC\n210e9,0.3\n")
        f.write("*SOLID SECTION,ELSET=EALL,MATERIAL=STEEL\n*STEP\n*STATIC\n*DLOAD\n")
        for e, lf in loads:
            f.write(f"{e + 1},P{lf + 1},1e6\n")
        f.write("*NODE FILE,NSET=ND\nS\n*END STEP\n")
    return d + 1


def syy_at(frd, node):
    block = False
    for line in open(frd):
        if line.startswith(" -4  STRESS"):
            block = True
            continue
        if block and line.startswith(" -3"):
            break
        if block and line.startswith(" -1"):
            n = int(line[3:13])
            vals = [float(line[13 + 12 * i:25 + 12 * i]) for i in range(6)]
            if n == node:
                return vals[1]
    return float("nan")


def ours(exe, k):
    """Wall time of one whole elastic process on LE10 P2 k, and its first step (s)."""
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    t0 = time.monotonic()
    out = subprocess.run([exe, "--le10-once", str(k)], env=env, check=True,
                         capture_output=True, text=True).stdout.splitlines()
    wall = time.monotonic() - t0
    head, row = out[0].split(","), out[1].split(",")
    return wall, float(row[head.index("first_step_s")])


def run_ccx(tmp):
    env = dict(os.environ, OMP_NUM_THREADS="1", CCX_NPROC_EQUATION_SOLVER="1")
    t0 = time.monotonic()
    subprocess.run(["ccx", "-i", "le10"], cwd=tmp, env=env, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.monotonic() - t0


def main():
    exe = sys.argv[2] if len(sys.argv) > 2 else None
    reps = int(os.environ.get("ELASTIC_PEER_REPS", "3")) if exe else 1
    print("case,k,ccx_wall_s,ccx_syy_D,ccx_err" +
          (",elastic_process_s,elastic_first_step_s,ratio,reps" if exe else ""))
    files = sorted(glob.glob(os.path.join(sys.argv[1], "le10_k*.txt")),
                   key=lambda p: int(re.findall(r"k(\d+)", p)[-1]))
    for path in files:
        k = int(re.findall(r"k(\d+)", path)[-1])
        xyz, tets, tris = read_dump(path)
        with tempfile.TemporaryDirectory() as tmp:
            node = write_inp(os.path.join(tmp, "le10.inp"), xyz, tets, tris)
            walls, mine, first = [], [], []
            for _ in range(reps):  # in turn, so both see the same machine load
                walls.append(run_ccx(tmp))
                if exe:
                    w, f1 = ours(exe, k)
                    mine.append(w)
                    first.append(f1)
            s = syy_at(os.path.join(tmp, "le10.frd"), node)
        wall = statistics.median(walls)
        line = f"le10,{k},{wall:.4f},{s:.6e},{s / -5.38e6 - 1:.6e}"
        if exe:
            w = statistics.median(mine)
            line += f",{w:.4f},{statistics.median(first):.4f},{wall / w:.3f},{reps}"
        print(line, flush=True)


if __name__ == "__main__":
    main()
