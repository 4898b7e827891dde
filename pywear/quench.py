"""Helpers for the quench effect (plugin ``quench``): Maynier hardness, seed 000's mixture
rule, Vickers to Rockwell C, and the Jominy end-quench test as a ready-made scene.

The formulas are the ones plugins/quench/hardness.c implements (docs/quench.md, PHYSICS.md
section 3), so a value computed here is the value the plugin writes into its ``hardness``
field for the same cooling rate and phase fractions.

    >>> hv = pywear.quench.maynier({"C": 0.25, "Si": 0.25, "Mn": 0.75, "Cr": 1.05,
    ...                             "Mo": 0.22}, 1e5)
    >>> round(hv["martensite"], 2)
    501.05
    >>> pywear.quench.hv_to_hrc(513)
    50.0
"""

import math
import warnings

__all__ = ["maynier", "mix", "hv_to_hrc", "jominy", "ELEMENTS", "FORMS", "FITTED_DOMAIN",
           "HRC_RANGE_HV", "JOMINY_PARAMETERS", "JOMINY_DISTANCES_MM"]

#: composition keys maynier() knows (wt %); a missing one counts as 0
ELEMENTS = ("C", "Si", "Mn", "Ni", "Cr", "Mo", "V")
#: "log10": Maynier et al. (1978) as Li et al. (1998) Eqs. 27-29 reproduce it;
#: "seed": seed 000's printed form (ln Vr, no 11 Mn in HV_M, 233 C in HV_F+P)
FORMS = ("log10", "seed")
#: the Maynier / Li fitted domain (wt %) the plugin warns outside of (docs/quench.md)
FITTED_DOMAIN = {"C": (0.1, 0.5), "Si": (0.0, 1.0), "Mn": (0.0, 2.0), "Ni": (0.0, 4.0),
                 "Cr": (0.0, 3.0), "Mo": (0.0, 1.0), "V": (0.0, 0.2)}

# ASTM E140 points (PHYSICS.md section 3), as hardness.c's q_hv_to_hrc holds them.
_E140_HV = (238.0, 266.0, 302.0, 345.0, 392.0, 446.0, 513.0, 544.0, 595.0, 697.0)
_E140_HRC = (20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0, 52.0, 55.0, 60.0)
#: the Vickers range hv_to_hrc converts (HV)
HRC_RANGE_HV = (_E140_HV[0], _E140_HV[-1])

_PHASES = ("ferrite", "pearlite", "bainite", "martensite", "austenite")
_HV_KEYS = ("martensite", "bainite", "ferrite_pearlite")


def _real(value, what):
    """value as a float when it is a finite real number (bool refused), else ValueError."""
    if isinstance(value, bool):
        raise ValueError(f"{what} = {value!r}: must be a finite number")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{what} = {value!r}: must be a finite number") from None
    if not math.isfinite(x):
        raise ValueError(f"{what} = {value!r}: must be a finite number")
    return x


def _composition(composition):
    if not hasattr(composition, "items"):
        raise ValueError(f"maynier: composition must be a dict of wt % by element "
                         f"({', '.join(ELEMENTS)}), not {type(composition).__name__}")
    c = dict.fromkeys(ELEMENTS, 0.0)
    for key, value in composition.items():
        if key not in c:
            raise ValueError(f"maynier: unknown composition key {key!r}; the known ones are "
                             f"{', '.join(ELEMENTS)} (wt %, a missing one counts as 0)")
        x = _real(value, f"maynier: composition[{key!r}]")
        if x < 0:
            raise ValueError(f"maynier: composition[{key!r}] = {value!r} wt %: must be >= 0")
        c[key] = x
    if c["C"] > 2.0:
        raise ValueError(f"maynier: composition['C'] = {c['C']!r} wt %: above 2 % this is no "
                         "steel (the plugin refuses it too)")
    outside = [f"{k} = {c[k]:g} (fitted {lo:g}-{hi:g})" for k, (lo, hi) in FITTED_DOMAIN.items()
               if not lo <= c[k] <= hi]
    if outside:
        warnings.warn("maynier: composition outside the Maynier/Li fitted domain: "
                      + ", ".join(outside) + " wt %", stacklevel=3)
    return c


def maynier(composition, cooling_rate, form="log10"):
    """Maynier hardness (HV) of each phase for a steel cooled at Vr through 700 °C.

    composition: {element: wt %} with keys among C, Si, Mn, Ni, Cr, Mo, V (a missing one is 0;
    an unknown one, a negative or non-finite value, or C > 2 % is a ValueError; outside the
    fitted domain FITTED_DOMAIN a warning).  cooling_rate: Vr, the cooling rate at 700 °C in
    °C/h (= K/h, the plugin's ``cooling_rate_700`` field), finite and > 0.  form: "log10"
    (Maynier et al. 1978; Li et al. 1998 Eqs. 27-29) or "seed" (seed 000 as printed: ln Vr,
    no 11 Mn term in HV_M, 233 C instead of 223 C in HV_F+P), exactly as hardness.c.

    Returns {"martensite": HV_M, "bainite": HV_B, "ferrite_pearlite": HV_F+P}.
    """
    if form not in FORMS:
        raise ValueError(f"maynier: form = {form!r}: must be one of {', '.join(FORMS)}")
    c = _composition(composition)
    vr = _real(cooling_rate, "maynier: cooling_rate")
    if not vr > 0:
        raise ValueError(f"maynier: cooling_rate = {cooling_rate!r} °C/h: must be > 0 (Vr, "
                         "the cooling rate at 700 °C)")
    seed = form == "seed"
    lv = math.log(vr) if seed else math.log10(vr)
    C, Si, Mn, Ni, Cr, Mo, V = (c[k] for k in ELEMENTS)
    # Term by term in hardness.c's order, so the sums round the same way.
    hm = (127 + 949 * C + 27 * Si + (0 if seed else 11 * Mn) + 8 * Ni + 16 * Cr + 21 * lv)
    hb = (-323 + 185 * C + 330 * Si + 153 * Mn + 65 * Ni + 144 * Cr + 191 * Mo
          + (89 + 53 * C - 55 * Si - 22 * Mn - 10 * Ni - 20 * Cr - 33 * Mo) * lv)
    hfp = (42 + (233 if seed else 223) * C + 53 * Si + 30 * Mn + 12.6 * Ni + 7 * Cr + 19 * Mo
           + (10 - 19 * Si + 4 * Ni + 8 * Cr + 130 * V) * lv)
    return {"martensite": hm, "bainite": hb, "ferrite_pearlite": hfp}


def mix(fractions, hv):
    """Seed 000 Eq. 1: HV = X_M HV_M + X_B HV_B + (X_F + X_P) HV_F+P.

    fractions: {phase: fraction} with keys among ferrite, pearlite, ferrite_pearlite,
    bainite, martensite, austenite (missing = 0; each in [0, 1], their sum at most 1).
    hv: the dict maynier() returns.  As the plugin does (q_mix_hardness), the mixture is taken
    over the transformed fraction X_F + X_P + X_B + X_M, because retained austenite has no
    Maynier hardness; that is Eq. 1 itself when no austenite is left.  Nothing transformed
    is a ValueError.
    """
    if not hasattr(fractions, "items"):
        raise ValueError(f"mix: fractions must be a dict of phase fractions, not "
                         f"{type(fractions).__name__}")
    known = _PHASES + ("ferrite_pearlite",)
    x = dict.fromkeys(known, 0.0)
    for key, value in fractions.items():
        if key not in x:
            raise ValueError(f"mix: unknown phase {key!r}; the known ones are "
                             f"{', '.join(known)}")
        f = _real(value, f"mix: fractions[{key!r}]")
        if not 0.0 <= f <= 1.0:
            raise ValueError(f"mix: fractions[{key!r}] = {value!r}: must be in [0, 1]")
        x[key] = f
    if sum(x.values()) > 1.0 + 1e-9:
        raise ValueError(f"mix: the fractions sum to {sum(x.values())!r}, more than 1")
    if not hasattr(hv, "get"):
        raise ValueError("mix: hv must be the dict maynier() returns")
    h = {}
    for key in _HV_KEYS:
        if key not in hv:
            raise ValueError(f"mix: hv lacks {key!r} (it needs {', '.join(_HV_KEYS)}, as "
                             "maynier() returns)")
        h[key] = _real(hv[key], f"mix: hv[{key!r}]")
    fp = x["ferrite"] + x["pearlite"] + x["ferrite_pearlite"]
    total = fp + x["bainite"] + x["martensite"]
    if not total > 0:
        raise ValueError("mix: nothing transformed (ferrite + pearlite + bainite + martensite "
                         "= 0): austenite has no Maynier hardness")
    return (fp * h["ferrite_pearlite"] + x["bainite"] * h["bainite"]
            + x["martensite"] * h["martensite"]) / total


def hv_to_hrc(hv):
    """Vickers (HV) to Rockwell C by linear interpolation between the ASTM E140 points of
    PHYSICS.md section 3; a value outside 238-697 HV (HRC 20-60) is a ValueError."""
    x = _real(hv, "hv_to_hrc: hv")
    lo, hi = HRC_RANGE_HV
    if not lo <= x <= hi:
        raise ValueError(f"hv_to_hrc: {hv!r} HV is outside the ASTM E140 range "
                         f"{lo:g}-{hi:g} HV (HRC 20-60) this conversion covers")
    for i in range(len(_E140_HV) - 1):
        if x <= _E140_HV[i + 1]:
            return (_E140_HRC[i] + (x - _E140_HV[i]) * (_E140_HRC[i + 1] - _E140_HRC[i])
                    / (_E140_HV[i + 1] - _E140_HV[i]))
    return _E140_HRC[-1]  # pragma: no cover - x == hi returns in the loop


# ---- Jominy ---------------------------------------------------------------------------------
#: the quench parameters the C Jominy test (tests/c/plugins_quench/test_quench_scene.c) sets:
#: the jet is the still-water table times 3 (an estimate: a jet keeps the face wetted), the
#: side and the top are insulated (the side loses little in the minutes that matter)
JOMINY_PARAMETERS = {"quenchant": "water", "cooled": "bottom", "insulated": "side,top",
                     "dt": 2.0, "h_scale": 3.0, "rtol": 1e-5, "atol": 1e-2}
JOMINY_DISTANCES_MM = (1.5, 3, 5, 7, 9, 11, 13, 15, 20, 25, 30, 40, 50)
_BAR_RADIUS, _BAR_LENGTH = 0.0125, 0.1  # m: EN ISO 642, 25 mm x 100 mm


def jominy(steel="25CrMo4", distances_mm=JOMINY_DISTANCES_MM, *, nr=3, nz=50,
           max_time_s=3600.0, hv_settled=0.05,
           austenite_settled=1e-3, **options):
    """The Jominy end-quench test (EN ISO 642) of a steel, run with the quench effect.

    The bar is 25 mm in diameter and 100 mm long (``Mesh.cylinder``, z from 0 at the quenched
    end, P1, nr x nz cells: 3 x 50 by default, 2499 nodes, the C Jominy test's mesh), the
    water jet cools the bottom face, side and top are insulated: the parameters of
    JOMINY_PARAMETERS, as the C test sets them; ``options`` override or add quench parameters
    (``h_scale=2``, ``maynier="seed"``, ``dt=1`` ...).

    It runs until the sampled points are cold: in chunks of 50 s of quench time until every
    sampled node has a hardness and, over the last chunk, neither its hardness changed by more
    than hv_settled HV nor its austenite by more than austenite_settled: the transformations
    are over there but for Koistinen-Marburger martensite still creeping on as the bar goes
    from about 320 K to the bath (a fraction of an HV).  With the defaults this is at 1250 s,
    50 s past the C test's quench time, so the curve is the C test's to within the slow end of
    the bainite at the far samples (the far, top end of the bar, beyond them, is still warm).  A RuntimeError if that takes more than max_time_s.

    Returns a dict: distances_mm, hardness_HV, hardness_HRC (None where outside 238-697 HV),
    cooling_rate_700_K_per_s, martensite, bainite, ferrite, pearlite, austenite (fractions),
    temperature_K, sampled at the nodes on the axis nearest to each distance; plus time_s
    (quench time run), nodes and parameters (those set).
    """
    import numpy as np

    from .mesh import Mesh
    from .scene import Scene

    dists = [_real(d, "jominy: distances_mm entry") for d in distances_mm]
    for d in dists:
        if not 0.0 <= d <= 1e3 * _BAR_LENGTH:
            raise ValueError(f"jominy: distance {d!r} mm is not on the 0-100 mm bar")
    max_time = _real(max_time_s, "jominy: max_time_s")
    params = dict(JOMINY_PARAMETERS, steel=steel)
    params.update(options)
    dt = _real(params["dt"], "jominy: dt")
    if not dt > 0:
        raise ValueError(f"jominy: dt = {dt!r} s: must be > 0")
    chunk = max(1, int(math.ceil(50.0 / dt)))

    with Scene() as scene:
        scene.set_mesh(Mesh.cylinder(_BAR_RADIUS, _BAR_LENGTH, int(nr), int(nz), 1))
        scene.add_effect("quench", "quench", **params)
        scene.setup()
        nodes = np.array(scene.mesh.nodes, dtype=float)
        # The node nearest to (0, 0, d) (argmin: the first of equals, as the C test's search).
        idx = [int(np.argmin(np.sum((nodes - (0.0, 0.0, 1e-3 * d)) ** 2, axis=1)))
               for d in dists]

        def watched():
            return [np.array(scene.field(f), dtype=float)[idx] for f in ("hardness", "austenite")]

        prev, steps = watched(), 0
        while True:
            scene.run(chunk)
            steps += chunk
            now = watched()
            if (np.all(np.isfinite(now[0])) and np.all(np.isfinite(prev[0]))
                    and np.max(np.abs(now[0] - prev[0])) <= hv_settled
                    and np.max(np.abs(now[1] - prev[1])) <= austenite_settled):
                break
            if steps * dt >= max_time:
                raise RuntimeError(f"jominy: the bar still transforms after {steps * dt:g} s "
                                   f"(max_time_s = {max_time:g})")
            prev = now
        sample = {name: np.array(scene.field(name), dtype=float)[idx]
                  for name in ("hardness", "cooling_rate_700", "martensite", "bainite",
                               "ferrite", "pearlite", "austenite", "temperature")}
        hvs = [float(v) for v in sample["hardness"]]
        hrc = []
        for v in hvs:
            lo, hi = HRC_RANGE_HV
            hrc.append(hv_to_hrc(v) if math.isfinite(v) and lo <= v <= hi else None)
        return {
            "steel": steel,
            "distances_mm": dists,
            "hardness_HV": hvs,
            "hardness_HRC": hrc,
            "cooling_rate_700_K_per_s": [float(v) / 3600.0 for v in sample["cooling_rate_700"]],
            "martensite": [float(v) for v in sample["martensite"]],
            "bainite": [float(v) for v in sample["bainite"]],
            "ferrite": [float(v) for v in sample["ferrite"]],
            "pearlite": [float(v) for v in sample["pearlite"]],
            "austenite": [float(v) for v in sample["austenite"]],
            "temperature_K": [float(v) for v in sample["temperature"]],
            "time_s": steps * dt,
            "nodes": int(nodes.shape[0]),
            "parameters": params,
        }
