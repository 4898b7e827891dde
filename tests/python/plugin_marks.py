"""Skip marks for the tests of one plugin: the plugin may be left out of a build (a meson
feature turned off, a dependency missing) or not be on WEAR_PLUGIN_PATH."""

import pytest

import pywear


def plugin_built(name):
    try:
        return pywear.registry.info(name).built
    except pywear.WearError:
        return False


def needs_plugin(name):
    return pytest.mark.skipif(not plugin_built(name),
                              reason=f"the {name} plugin is not built or not on the path")
