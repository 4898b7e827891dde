/* A scratch checkpoint for the C tests: a unique name in the temporary directory for an .h5
 * file and its .xdmf sidecar, removed afterwards. */
#ifndef WEAR_TEST_SCRATCH_H
#define WEAR_TEST_SCRATCH_H
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

typedef struct TestScratch {
  char base[64]; /* the reserved name (an empty file) */
  char h5[72], xdmf[72];
} TestScratch;

/* 0, or -1 when no name could be reserved. */
static inline int test_scratch_make(TestScratch *t, const char *what) {
  snprintf(t->base, sizeof t->base, "/tmp/wear_test_%s_XXXXXX", what);
  int fd = mkstemp(t->base);
  if (fd < 0)
    return -1;
  close(fd);
  snprintf(t->h5, sizeof t->h5, "%s.h5", t->base);
  snprintf(t->xdmf, sizeof t->xdmf, "%s.xdmf", t->base);
  return 0;
}

static inline void test_scratch_remove(const TestScratch *t) {
  unlink(t->h5);
  unlink(t->xdmf);
  unlink(t->base);
}
#endif
