/* File wear-misnamed.so whose descriptor says "probe": a duplicate/misnamed module. */
#include "common.h"
TEST_PLUGIN("probe", WEAR_PLUGIN_ABI, NULL, NULL)
