/* Hertz-Mindlin (no slip) with EDEM's formulas (PHYSICS.md §1):
 *   F_n  = 4/3 E* sqrt(R*) delta^{3/2}              S_n = 2 E* sqrt(R* delta)
 *   F_nd = -2 sqrt(5/6) beta sqrt(S_n m*) v_n
 *   F_t  = -S_t delta_t                              S_t = 8 G* sqrt(R* delta)
 *   F_td = -2 sqrt(5/6) beta sqrt(S_t m*) v_t
 *   |F_t| <= mu F_n
 * beta here is the magnitude of EDEM's (negative) damping ratio, so the damping always opposes
 * the relative motion.
 *
 * The two settings where codes disagree (docs/dem.md):
 *   clamp  (parameter clamp_attractive): F_n = max(F_n + F_nd, 0); off by default, which
 *          is LIGGGHTS' default (limitForce off) and lets the damped force turn attractive
 *          at the end of a contact.
 *   coulomb (parameter coulomb): "total" (the default) tests spring + damping (LAMMPS,
 *          Chrono DEM-Engine), so |F_t| <= mu F_n always; "spring" tests the spring part only
 *          and drops the tangential damping while sliding (LIGGGHTS): a contact that starts
 *          with a large tangential speed gets an unlimited damping force c_t v_t in its first
 *          step (+13 % deceleration over the first fifth of a slide in test_dem_friction).
 *          In both the history is cut back so that the spring
 *          alone (spring) or spring + damping (total) sits on the Coulomb limit.
 *   The Coulomb limit uses mu times the normal force actually applied (never negative).
 *
 * The tangential displacement is carried in the tangent plane: each call first removes its
 * normal component and restores its length (a rigid rotation of the contact frame), then adds
 * v_t dt. */
#include "contact_hertz.h"

void dem_hertz(const DemModel *m, const DemPair *pp, double delta, double rstar, double mstar,
               const double n[3], const double vc[3], double dt_hist, double ht[3],
               DemContactOut *out) {
  dem_hertz_inline(m, pp, delta, rstar, mstar, n, vc, dt_hist, ht, out, 1);
}
