wear_plugin_decay = shared_module('wear-decay', 'decay.c', kwargs: plugin_kwargs)
