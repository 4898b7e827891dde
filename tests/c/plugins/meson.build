# Deliberately broken or conflicting modules for the loader tests.  They live in their own
# directory (WEAR_TEST_PLUGINS) and are only on the plugin path of the C tests.
test_plugin_targets = []
foreach name : ['badabi', 'misnamed', 'cyclea', 'cycleb', 'orphan']
  test_plugin_targets += shared_module('wear-' + name, name + '.c', name_prefix: '',
    dependencies: [wear_dep], install: false)
endforeach
