/* wear_closest_point_triangle against hand-placed points in each Voronoi region of a right
 * triangle in the z = 0 plane: the answers are exact in binary floating point. */
#include "check.h"
#include "wear/plugin.h"

static void expect(const double p[3], const double q0[3], int feature, int ea, int eb) {
  const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0};
  double q[3];
  int f = -1, i = -1, j = -1;
  wear_closest_point_triangle(p, a, b, c, q, &f, &i, &j);
  for (int k = 0; k < 3; k++)
    CHECK_CLOSE(q[k], q0[k], 0, "exact: dyadic coordinates");
  CHECK(f == feature && i == ea && j == eb);
}

int main(void) {
  expect((double[]){0.25, 0.25, 2}, (double[]){0.25, 0.25, 0}, 0, 0, 0);  /* face, above */
  expect((double[]){0.25, 0.25, -2}, (double[]){0.25, 0.25, 0}, 0, 0, 0); /* face, below */
  expect((double[]){-1, -1, 0.5}, (double[]){0, 0, 0}, 2, 0, 0);          /* vertex a */
  expect((double[]){2, -0.5, 0}, (double[]){1, 0, 0}, 2, 1, 1);           /* vertex b */
  expect((double[]){-0.5, 3, 0}, (double[]){0, 1, 0}, 2, 2, 2);           /* vertex c */
  expect((double[]){0.5, -1, 1}, (double[]){0.5, 0, 0}, 1, 0, 1);         /* edge ab */
  expect((double[]){-1, 0.5, 1}, (double[]){0, 0.5, 0}, 1, 0, 2);         /* edge ac */
  expect((double[]){1, 1, 0}, (double[]){0.5, 0.5, 0}, 1, 1, 2);          /* edge bc */
  CHECK_DONE();
}
