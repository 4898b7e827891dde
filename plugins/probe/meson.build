wear_plugin_probe = shared_module('wear-probe', 'probe.c', kwargs: plugin_kwargs)
