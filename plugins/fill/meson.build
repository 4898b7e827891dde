wear_plugin_fill = shared_module('wear-fill', 'fill.c', kwargs: plugin_kwargs)
