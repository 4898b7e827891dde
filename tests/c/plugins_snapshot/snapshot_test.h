/* Helpers of the snapshot plugin's tests: a small scene with particles, a moving surface,
 * fields on both and a time effect; and reading a snapshot file back with HDF5's C API. */
#ifndef WEAR_SNAPSHOT_TEST_H
#define WEAR_SNAPSHOT_TEST_H
#include <dirent.h>
#include <hdf5.h>
#include <limits.h>
#include <unistd.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "wear/wear.h"

#define NPART 7
/* decay of the particle field: dt per outer step and time constant */
#define DT 0.1
#define TAU 2.0

/* A fresh directory under TMPDIR (or /tmp) for one test's files. */
static inline void snap_tmpdir(char *dir, size_t size, const char *tag) {
  const char *base = getenv("TMPDIR");
  snprintf(dir, size, "%s/wear-%s-XXXXXX", base && base[0] ? base : "/tmp", tag);
  if (!mkdtemp(dir)) {
    perror("mkdtemp");
    exit(1);
  }
}

/* Remove a test directory and the files in it (the tests make no subdirectories); kept when
 * SNAPSHOT_TEST_KEEP is set, to look at the files. */
static inline void snap_rmdir(const char *dir) {
  if (getenv("SNAPSHOT_TEST_KEEP"))
    return;
  DIR *d = opendir(dir);
  if (!d)
    return;
  char path[PATH_MAX + 256];
  for (struct dirent *ent; (ent = readdir(d)) != NULL;) {
    if (!strcmp(ent->d_name, ".") || !strcmp(ent->d_name, ".."))
      continue;
    snprintf(path, sizeof path, "%s/%s", dir, ent->d_name);
    unlink(path);
  }
  closedir(d);
  rmdir(dir);
}

/* Particles with distinct, non-round values in every array, a surface 'tool' (two triangles)
 * translating at (1, 0, 0.5) m/s and turning at 0.7 rad/s about z through (0.1, 0, 0), a
 * surface field 'wear_depth' (per triangle, 2 components), a particle field 'temperature'
 * relaxed by a decay effect (clock: time, DT per step) and a snapshot effect 'snap' writing to
 * prefix (its interval or every set by the caller). */
static inline WearScene *snap_scene(WearCtx *ctx, const char *prefix, WearEffect **snap) {
  WearScene *s = NULL;
  CHECK_OK(ctx, wear_scene_create(ctx, &s));
  if (!s)
    return NULL;
  double xyz[3 * NPART], r[NPART];
  int32_t mat[NPART];
  for (int i = 0; i < NPART; i++) {
    xyz[3 * i] = 0.01 * i + 1.0 / 3.0;
    xyz[3 * i + 1] = -0.02 * i + 1.0 / 7.0;
    xyz[3 * i + 2] = 0.003 * i * i;
    r[i] = 1e-3 * (1.0 + i / 11.0);
    mat[i] = i % 2;
  }
  WearParticles *p = wear_scene_particles(s);
  CHECK_OK(ctx, wear_particles_add(p, NPART, xyz, r, mat, 2650.0));
  for (int k = WEAR_P_VELOCITY; k <= WEAR_P_TORQUE; k++) {
    double *a = wear_particles_array(p, k);
    for (int i = 0; i < 3 * NPART; i++)
      a[i] = (k + 1) * 0.1 * (i + 1) / 3.0;
  }
  const double sxyz[12] = {0, 0, 0, 0.2, 0, 0, 0.2, 0.1, 0, 0, 0.1, 0.05};
  const int64_t tris[6] = {0, 1, 2, 0, 2, 3};
  const int32_t reg[2] = {0, 1};
  WearSurface *tool = NULL;
  CHECK_OK(ctx, wear_scene_add_surface(s, "tool", 4, sxyz, 2, tris, reg, &tool));
  const double v[3] = {1.0, 0.0, 0.5}, om[3] = {0, 0, 0.7}, org[3] = {0.1, 0, 0};
  CHECK_OK(ctx, wear_surface_set_motion(tool, v, om, org));
  WearField *f = NULL;
  CHECK_OK(ctx, wear_scene_add_field(s, "wear_depth", "m", WEAR_LOC_SURFACE, 2, "tool", &f));
  for (int i = 0; f && i < 4; i++)
    wear_field_data(f)[i] = 1e-6 * (i + 1) / 3.0;
  CHECK_OK(ctx, wear_scene_add_field(s, "temperature", "K", WEAR_LOC_PARTICLE, 1, NULL, &f));
  for (int i = 0; f && i < NPART; i++)
    wear_field_data(f)[i] = 1000.0 + 10.0 * i;
  WearEffect *decay = NULL;
  CHECK_OK(ctx, wear_scene_add_effect(s, "cool", "decay", &decay));
  CHECK_OK(ctx, wear_effect_set_string(decay, "field", "temperature"));
  CHECK_OK(ctx, wear_effect_set_real(decay, "tau", TAU));
  CHECK_OK(ctx, wear_effect_set_real(decay, "target", 300.0));
  CHECK_OK(ctx, wear_effect_set_real(decay, "dt", DT));
  CHECK_OK(ctx, wear_scene_add_effect(s, "snap", "snapshot", snap));
  CHECK_OK(ctx, wear_effect_set_string(*snap, "output", prefix));
  return s;
}

/* Read a whole dataset of a snapshot file as doubles, int64 or int32 (by mtype) into a new
 * buffer; *n: number of elements.  NULL when it is missing. */
static inline void *snap_read(const char *path, const char *dset, hid_t mtype, size_t esize,
                              int64_t *n) {
  *n = -1;
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0)
    return NULL;
  void *buf = NULL;
  hid_t d = H5Dopen2(f, dset, H5P_DEFAULT);
  if (d >= 0) {
    hid_t sp = H5Dget_space(d);
    hssize_t count = H5Sget_simple_extent_npoints(sp);
    buf = malloc(count > 0 ? (size_t)count * esize : 1);
    if (buf && (count == 0 || H5Dread(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0))
      *n = (int64_t)count;
    H5Sclose(sp);
    H5Dclose(d);
  }
  H5Fclose(f);
  return buf;
}

/* A scalar numeric attribute of the root group. */
static inline int snap_root_attr(const char *path, const char *name, hid_t mtype, void *out) {
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0)
    return -1;
  int ok = -1;
  hid_t a = H5Aopen_by_name(f, "/", name, H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0 && H5Aread(a, mtype, out) >= 0)
    ok = 0;
  if (a >= 0)
    H5Aclose(a);
  H5Fclose(f);
  return ok;
}

/* Whole text of a file (NULL when missing). */
static inline char *snap_slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f)
    return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *text = malloc((size_t)n + 1);
  if (text && fread(text, 1, (size_t)n, f) != (size_t)n) {
    free(text);
    text = NULL;
  }
  if (text)
    text[n] = '\0';
  fclose(f);
  return text;
}

/* Occurrences of needle in text. */
static inline int snap_count(const char *text, const char *needle) {
  int n = 0;
  for (const char *p = text; p && (p = strstr(p, needle)); p += strlen(needle))
    n++;
  return n;
}
#endif
