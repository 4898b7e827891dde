/* Requires a field nobody provides. */
#include "common.h"
static const char *const req[] = {"nobody_provides_this", 0};
TEST_PLUGIN("orphan", WEAR_PLUGIN_ABI, req, NULL)
