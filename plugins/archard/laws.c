/* Wear laws (PHYSICS.md section 2).
 *
 * Archard as EDEM applies it: Q = W F_n d_t per contact, W = K / H in m^2/N (1/Pa); the
 * plugin receives sum(F_n d_t) per triangle from the DEM and multiplies by W (constant, or
 * K / H(x) from a hardness field in HV converted to Pa).
 *
 * Seed 000's regression, its Eq. 9 (ASTM G65 fit):
 *   W [mm^3/m] = 9e-5 F/S + 1.03e-3 Ha/Hm + 7e-5 (F Ha)/(S Hm),
 * F in N, S = 2.64 cm^2, Ha and Hm in HV30, fitted for Ha in [600, 1100], Hm in [200, 800],
 * F in [10, 100] N.  Unit reading adopted: F/S in N/cm^2 (100 N on 2.64 cm^2 at Hm 500 gives
 * 0.0115 mm^3/m, the G65 magnitude); the seed's "stress in kPa" reading is available as an
 * option.  On a tool the local normal stress p replaces F/S (converted from Pa to the reading
 * unit here, at the formula's edge) and the volume per metre of sliding of the S specimen
 * becomes a depth per metre of sliding, W / S. */
#include <math.h>
#include <string.h>

#include "archard.h"

int archard_hardness_to_pa(double value, const char *unit, double *pa) {
  static const struct {
    const char *unit;
    double factor;
  } units[] = {{"HV", ARCHARD_HV_TO_PA}, {"HV30", ARCHARD_HV_TO_PA}, {"HV10", ARCHARD_HV_TO_PA},
               {"HV1", ARCHARD_HV_TO_PA}, {"Pa", 1.0},  {"kPa", 1e3},
               {"MPa", 1e6},              {"GPa", 1e9}};
  for (size_t i = 0; unit && i < sizeof units / sizeof units[0]; i++)
    if (!strcmp(unit, units[i].unit)) {
      *pa = value * units[i].factor;
      return 0;
    }
  return -1;
}

double choteborsky_rate(double F, double S, double Ha, double Hm) {
  return CHOTEBORSKY_A * F / S + CHOTEBORSKY_B * Ha / Hm + CHOTEBORSKY_C * F * Ha / (S * Hm);
}

/* Pa -> the unit the coefficients belong to. */
static double stress_reading(double p, int stress_unit) {
  return stress_unit == ARCHARD_STRESS_KPA ? p / 1e3 : p / 1e4;
}

double choteborsky_depth_per_slide(double p, double Ha, double Hm, int stress_unit) {
  const double f_over_s = stress_reading(p, stress_unit);
  const double w_mm3_per_m = choteborsky_rate(f_over_s * CHOTEBORSKY_S_CM2, CHOTEBORSKY_S_CM2,
                                              Ha, Hm);
  return w_mm3_per_m * 1e-9 / (CHOTEBORSKY_S_CM2 * 1e-4); /* m^3/m over m^2 */
}

void choteborsky_stress_domain(int stress_unit, double *p_min, double *p_max) {
  const double to_pa = stress_unit == ARCHARD_STRESS_KPA ? 1e3 : 1e4;
  *p_min = CHOTEBORSKY_F_MIN / CHOTEBORSKY_S_CM2 * to_pa;
  *p_max = CHOTEBORSKY_F_MAX / CHOTEBORSKY_S_CM2 * to_pa;
}

int choteborsky_out_of_domain(double p, double Ha, double Hm, int stress_unit) {
  double lo, hi;
  choteborsky_stress_domain(stress_unit, &lo, &hi);
  int bits = 0;
  if (!(p >= lo * (1 - 1e-12) && p <= hi * (1 + 1e-12)))
    bits |= 1;
  if (!(Ha >= CHOTEBORSKY_HA_MIN && Ha <= CHOTEBORSKY_HA_MAX))
    bits |= 2;
  if (!(Hm >= CHOTEBORSKY_HM_MIN && Hm <= CHOTEBORSKY_HM_MAX))
    bits |= 4;
  return bits;
}
