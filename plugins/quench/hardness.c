/* Hardness: see hardness.h.  Maynier, Jungmann, Dollet, in Hardenability Concepts with
 * Applications to Steel (AIME 1978) 518; reproduced with log10 by Li et al., Metall. Mater.
 * Trans. B 29 (1998) 661, Eqs. 27-29. */
#include "hardness.h"

#include <math.h>

QHardness q_maynier(const QComposition *c, double vr, int form) {
  QHardness h;
  const int seed = form == Q_MAYNIER_SEED;
  const double lv = seed ? log(vr) : log10(vr);
  /* The seed prints HV_M without the 11 Mn term and HV_F+P with 233 C instead of 223 C. */
  h.martensite = 127 + 949 * c->C + 27 * c->Si + (seed ? 0 : 11 * c->Mn) + 8 * c->Ni +
                 16 * c->Cr + 21 * lv;
  h.bainite = -323 + 185 * c->C + 330 * c->Si + 153 * c->Mn + 65 * c->Ni + 144 * c->Cr +
              191 * c->Mo +
              (89 + 53 * c->C - 55 * c->Si - 22 * c->Mn - 10 * c->Ni - 20 * c->Cr - 33 * c->Mo) *
                  lv;
  h.ferrite_pearlite = 42 + (seed ? 233 : 223) * c->C + 53 * c->Si + 30 * c->Mn +
                       12.6 * c->Ni + 7 * c->Cr + 19 * c->Mo +
                       (10 - 19 * c->Si + 4 * c->Ni + 8 * c->Cr + 130 * c->V) * lv;
  return h;
}

double q_mix_hardness(const QHardness *h, const double x[Q_NPHASE]) {
  double fp = x[Q_FERRITE] + x[Q_PEARLITE];
  double sum = fp + x[Q_BAINITE] + x[Q_MARTENSITE];
  if (!(sum > 0))
    return NAN;
  return (fp * h->ferrite_pearlite + x[Q_BAINITE] * h->bainite +
          x[Q_MARTENSITE] * h->martensite) /
         sum;
}

double q_hv_to_hrc(double hv) {
  static const double HV[] = {238, 266, 302, 345, 392, 446, 513, 544, 595, 697};
  static const double HRC[] = {20, 25, 30, 35, 40, 45, 50, 52, 55, 60};
  const int n = sizeof HV / sizeof HV[0];
  if (!(hv >= HV[0] && hv <= HV[n - 1]))
    return NAN;
  for (int i = 0; i < n - 1; i++)
    if (hv <= HV[i + 1])
      return HRC[i] + (hv - HV[i]) * (HRC[i + 1] - HRC[i]) / (HV[i + 1] - HV[i]);
  return HRC[n - 1];
}
