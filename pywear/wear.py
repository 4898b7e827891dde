"""Wear laws usable without a scene (the scene effect is ``archard``, docs/wear.md)."""

import math

__all__ = ["choteborsky_rate", "FITTED_DOMAIN"]

#: where seed 000 fitted its regression on ASTM G65 tests: F in N, Ha and Hm in HV30
FITTED_DOMAIN = {"F": (10.0, 100.0, "N"), "Ha": (600.0, 1100.0, "HV30"),
                 "Hm": (200.0, 800.0, "HV30")}


def choteborsky_rate(F, S, Ha, Hm, strict=True):
    """Seed 000's regression (its Eq. 9): wear rate W in mm^3 per metre of sliding,

        W = 9e-5 F/S + 1.03e-3 Ha/Hm + 7e-5 (F Ha)/(S Hm)

    F: load in N; S: loaded area in cm^2 (2.64 for the G65 specimen), so F/S is read as
    N/cm^2 (docs/wear.md argues this reading: it gives G65 magnitudes); Ha, Hm: abrasive and
    steel hardness in HV30.  Inputs outside the fitted domain (FITTED_DOMAIN) raise ValueError
    when strict, else are extrapolated.
    """
    values = {"F": F, "S": S, "Ha": Ha, "Hm": Hm}
    for key, value in values.items():
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f"choteborsky_rate: {key} = {value!r}: must be a finite number > 0")
    if strict:
        for key, (lo, hi, unit) in FITTED_DOMAIN.items():
            if not lo <= values[key] <= hi:
                raise ValueError(f"choteborsky_rate: {key} = {values[key]} {unit} is outside the "
                                 f"fitted domain [{lo:g}, {hi:g}] {unit} (pass strict=False to "
                                 "extrapolate)")
    return 9e-5 * F / S + 1.03e-3 * Ha / Hm + 7e-5 * F * Ha / (S * Hm)
