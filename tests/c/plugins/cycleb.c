#include "common.h"
static const char *const req[] = {"a_out", 0};
static const char *const prov[] = {"b_out", 0};
TEST_PLUGIN("cycleb", WEAR_PLUGIN_ABI, req, prov)
