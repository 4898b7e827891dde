/* Shared body of the loader test modules: a no-op plugin with a configurable descriptor. */
#include "wear/plugin.h"
#define TEST_PLUGIN(NAME, ABI, REQ, PROV)                                                  \
  static const WearPluginDescriptor descriptor = {                                         \
    .abi_version = (ABI), .name = (NAME), .version = "0", .license = "MIT",                \
    .summary = "loader test module", .requires = (REQ), .provides = (PROV),                \
    .clock = WEAR_CLOCK_ONCE};                                                             \
  const WearPluginDescriptor *wear_plugin_descriptor(void) { return &descriptor; }
