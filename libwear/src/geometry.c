/* Geometric kernels shared by plugins (declared in wear/plugin.h). */
#include <string.h>

#include "internal.h"

static double dot3(const double u[3], const double v[3]) {
  return u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
}

/* Ericson, Real-Time Collision Detection, section 5.1.5: Voronoi regions of the vertices,
 * then of the edges, else the face; exact for points on any side of the plane. */
void wear_closest_point_triangle(const double p[3], const double a[3], const double b[3],
                                 const double c[3], double q[3], int *feature, int *ea,
                                 int *eb) {
  double ab[3], ac[3], ap[3], bp[3], cp[3];
  for (int k = 0; k < 3; k++) {
    ab[k] = b[k] - a[k];
    ac[k] = c[k] - a[k];
    ap[k] = p[k] - a[k];
    bp[k] = p[k] - b[k];
    cp[k] = p[k] - c[k];
  }
  double d1 = dot3(ab, ap), d2 = dot3(ac, ap);
  if (d1 <= 0 && d2 <= 0) {
    memcpy(q, a, 3 * sizeof *q);
    *feature = 2, *ea = 0, *eb = 0;
    return;
  }
  double d3 = dot3(ab, bp), d4 = dot3(ac, bp);
  if (d3 >= 0 && d4 <= d3) {
    memcpy(q, b, 3 * sizeof *q);
    *feature = 2, *ea = 1, *eb = 1;
    return;
  }
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    double v = d1 / (d1 - d3);
    for (int k = 0; k < 3; k++)
      q[k] = a[k] + v * ab[k];
    *feature = 1, *ea = 0, *eb = 1;
    return;
  }
  double d5 = dot3(ab, cp), d6 = dot3(ac, cp);
  if (d6 >= 0 && d5 <= d6) {
    memcpy(q, c, 3 * sizeof *q);
    *feature = 2, *ea = 2, *eb = 2;
    return;
  }
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    double w = d2 / (d2 - d6);
    for (int k = 0; k < 3; k++)
      q[k] = a[k] + w * ac[k];
    *feature = 1, *ea = 0, *eb = 2;
    return;
  }
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    for (int k = 0; k < 3; k++)
      q[k] = b[k] + w * (c[k] - b[k]);
    *feature = 1, *ea = 1, *eb = 2;
    return;
  }
  double denom = 1.0 / (va + vb + vc);
  double v = vb * denom, w = vc * denom;
  for (int k = 0; k < 3; k++)
    q[k] = a[k] + ab[k] * v + ac[k] * w;
  *feature = 0, *ea = 0, *eb = 0;
}
