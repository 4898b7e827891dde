/* cyclea requires b_out and provides a_out; cycleb the reverse: a dependency cycle. */
#include "common.h"
static const char *const req[] = {"b_out", 0};
static const char *const prov[] = {"a_out", 0};
TEST_PLUGIN("cyclea", WEAR_PLUGIN_ABI, req, prov)
