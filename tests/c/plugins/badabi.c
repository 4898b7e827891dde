/* Claims a future plugin ABI: the loader must refuse it with both numbers. */
#include "common.h"
TEST_PLUGIN("badabi", WEAR_PLUGIN_ABI + 1, NULL, NULL)
