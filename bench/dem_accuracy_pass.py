"""One tool pass through a full bin of settled soil for bench/dem_accuracy.py, reading what
pywear.dem.tool_pass does not return: the wear input on the tool, per outer step.

The layout is tool_pass's full bin (window=None): slabs of a saved bin (pywear.dem.SoilSource)
laid from x = 0 with the bin's floor, sides and both end walls, each copy handed the contact
springs it had in the bin as tool_pass does (SoilSource.hand_over; none with
SoilSource(path, histories=False)), the tool (tool-local nodes:
leading edge at x = 0, bottom at z = 0) started two radii before the soil, ``depth`` below the
bed top, driven in +x.  After every outer step it reads the series row (force, contacts) and
the tool's per-triangle ``contact_force_slip`` (N m, Sigma F_n |v_t| dt over that outer step,
the dem plugin's accumulator with ``accumulate`` off), so each row gives a draft (N) and a
wear rate, Sigma F_n x slip per metre of travel (N m / m = N).
"""
import math
import time

import numpy as np

from pywear import dem


def mean_err(v):
    """Mean and its standard error of correlated rows: std / sqrt(n), widened for the lag-1
    autocorrelation rho of the rows as an AR(1) process, sqrt((1 + rho) / (1 - rho)) (rho
    clipped to [0, 0.9]; the rows are outer steps of 1 ms, and the draft's correlation time is
    a few of them, docs/dem.md).  Returns (mean, error, rho)."""
    v = np.asarray(v, dtype=float)
    n = len(v)
    if n < 3:
        return (float(np.mean(v)) if n else math.nan), math.nan, math.nan
    d = v - v.mean()
    rho = float(np.dot(d[:-1], d[1:]) / np.dot(d, d)) if np.dot(d, d) > 0 else 0.0
    rho_c = min(max(rho, 0.0), 0.9)
    err = float(np.std(v, ddof=1) / math.sqrt(n) * math.sqrt((1 + rho_c) / (1 - rho_c)))
    return float(v.mean()), err, rho


def full_bin_length(src, depth, travel):
    """tool_pass's full-bin length (m): the tool starts two radii before the soil."""
    rmax = float(src.r.max())
    return -2 * rmax + travel + 2 * depth + 4 * rmax


def springs_handed(src, depth, travel):
    """The contact histories wear_pass hands to the soil it lays out from ``src`` (a fresh
    SoilSource), counted by laying the soil out alone, without a run: one per row written."""
    from pywear.scene import Scene
    rmax = float(src.r.max())
    with Scene() as scene:
        xs, rs, _ = src.take(full_bin_length(src, depth, travel) - 2 * rmax)
        ids = scene.particles.add(xs, rs, 0, src.particle_density)
        return src.hand_over(scene, src.last, ids)


def wear_pass(src, tool, speed, depth, travel, test_zone, time_step_fraction=0.15,
              duration=1e-3, **dem_params):
    """Drive ``tool`` = (nodes, tris) through soil from ``src`` (a SoilSource) at ``speed``
    (m/s), ``depth`` (m) below the bed top, for ``travel`` (m).  test_zone = (x0, x1): the
    tool's leading-edge positions (m, soil starts at 0) whose outer steps are averaged.
    Returns a dict: draft_N, draft_err_N, wear_N (Sigma F_n slip per metre of travel),
    wear_err_N, contacts (CNSP), normal_N (Sigma F_n, from the normal impulse), slip_per_m
    (Sigma slip distance over the contacts per metre of travel), each with its error, rows,
    particles, particle_steps, histories (springs handed to the laid-out soil, each pair
    counted from both ends; 0 when src was made with histories=False), cpu_s (process time
    of the pass, setup included), wall_s, and the per-row series."""
    from pywear.scene import Scene
    cpu0, wall0 = time.process_time(), time.perf_counter()
    rmax = float(src.r.max())
    start = -2 * rmax
    lx = full_bin_length(src, depth, travel)
    ly = src.size[1]
    scene = Scene()
    dem_params.setdefault("history_field", src.history_field)  # the copies' springs come in it
    scene.add_effect("dem", "dem", materials=src.soil, wall_material="65Mn",
                     walls=dem.box_walls(lx, ly, ends=True), duration=duration,
                     time_step_fraction=time_step_fraction, tool="tool", **dem_params)
    nodes, tris = (np.asarray(t) for t in tool)
    scene.add_surface("tool", nodes + np.array([start, ly / 2, src.bed_height - depth]), tris)
    scene.surface("tool").set_motion((speed, 0, 0))
    xs, rs, ms = src.take(lx - 2 * rmax)
    xs[:, 0] += rmax  # no sphere crosses the end wall at x = 0
    ids = scene.particles.add(xs, rs, 0, src.particle_density)
    handed = src.hand_over(scene, src.last, ids)  # the springs each copy had in the bin
    scene.setup()
    nsteps = int(math.ceil(travel / speed / duration))
    wear_rows, normal_rows, slip_rows, psteps = [], [], [], 0.0
    for _ in range(nsteps):
        scene.run(1)
        fs = np.asarray(scene.field("contact_force_slip"))
        wear_rows.append(float(fs.sum()) / (speed * duration))
        # what the wear rate is made of: the mean normal force on the tool (N) and the slip
        # distance summed over its contacts per metre of travel (1)
        normal_rows.append(float(np.asarray(scene.field("normal_impulse")).sum()) / duration)
        slip_rows.append(float(np.asarray(scene.field("slip_distance")).sum())
                         / (speed * duration))
        row = scene.series("dem")
        psteps += float(row["particles"][-1]) * duration / float(row["substep"][-1])
    row = scene.series("dem")
    t = np.asarray(row["time"])
    x_mid = start + speed * (t - 0.5 * duration)  # leading edge at the middle of each step
    test = (x_mid >= test_zone[0]) & (x_mid < test_zone[1])
    draft = -np.asarray(row["force_x"])
    wear = np.asarray(wear_rows)
    cont = np.asarray(row["contacts"])
    d, de, drho = mean_err(draft[test])
    w, we, wrho = mean_err(wear[test])
    c, ce, _ = mean_err(cont[test])
    fn, fne, _ = mean_err(np.asarray(normal_rows)[test])
    sl, sle, _ = mean_err(np.asarray(slip_rows)[test])
    out = dict(draft_N=d, draft_err_N=de, draft_rho=drho, wear_N=w, wear_err_N=we,
               wear_rho=wrho, contacts=c, contacts_err=ce, normal_N=fn, normal_err_N=fne,
               slip_per_m=sl, slip_per_m_err=sle, rows=int(test.sum()),
               particles=len(rs), particle_steps=psteps, histories=handed,
               substep_s=float(row["substep"][-1]), rayleigh_s=float(row["rayleigh_step"][-1]),
               cpu_s=time.process_time() - cpu0, wall_s=time.perf_counter() - wall0,
               x=x_mid, draft_series=draft, wear_series=wear)
    scene.close()
    if not all(math.isfinite(v) for v in (d, w)):
        raise RuntimeError(f"wear_pass: non-finite result (draft {d}, wear {w}); test zone "
                           f"{test_zone} m holds {int(test.sum())} outer steps")
    return out
