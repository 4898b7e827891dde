/* Hardness from phases: Maynier et al. (1978) per-phase Vickers hardness from the cooling rate
 * at 700 degC, mixed by seed 000's Eq. 1, and Vickers -> Rockwell C from ASTM E140 points. */
#ifndef QUENCH_HARDNESS_H
#define QUENCH_HARDNESS_H

#include "metallurgy.h"

typedef enum QMaynierForm {
  Q_MAYNIER_LOG10 = 0, /* Maynier et al. 1978 as Li et al. 1998 Eqs. 27-29 reproduce it */
  Q_MAYNIER_SEED = 1   /* seed 000 Eqs. 2-4 exactly as printed: ln, no Mn term in HV_M,
                          233 C in HV_F+P */
} QMaynierForm;

typedef struct QHardness {
  double martensite, bainite, ferrite_pearlite; /* HV */
} QHardness;

/* vr: cooling rate at 700 degC in degC/h (= K/h), > 0; composition in wt%. */
QHardness q_maynier(const QComposition *c, double vr, int form);
/* Seed 000 Eq. 1 with ferrite counted with pearlite (PHYSICS.md section 3); fractions of
 * ferrite, pearlite, bainite, martensite.  Retained austenite has no Maynier hardness: the
 * mixture is taken over the transformed fraction (equal to Eq. 1 when no austenite is left). */
double q_mix_hardness(const QHardness *h, const double x[Q_NPHASE]);
/* HRC from HV by linear interpolation between the ASTM E140 points of PHYSICS.md; NAN below
 * 238 HV (HRC 20) or above 697 HV (HRC 60), where the table does not reach. */
double q_hv_to_hrc(double hv);
#endif
