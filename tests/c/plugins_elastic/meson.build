# Tests of the elasticity plugin, through the public scene API (suite 'plugins').  Each runs in
# well under 60 s on two shared cores; all are deterministic (fixed meshes; the DEM-driven test
# fills its bed from a seeded generator).
elastic_tests = {
  'patch': 'test_elastic_patch.c',
  'accuracy': 'test_elastic_accuracy.c',
  'cases': 'test_elastic_cases.c',
  'surface': 'test_elastic_surface.c',
  'dem': 'test_elastic_dem.c',
}
# the DEM-driven test needs the dem plugin (it skips, exit 77, when the DEM has no contact_force)
elastic_depends = [wear_plugin_elastic, wear_plugin_decay]
if is_variable('wear_plugin_dem')
  elastic_depends += wear_plugin_dem
endif
foreach name, src : elastic_tests
  if not fs.exists(src)
    continue
  endif
  exe = executable('test_elastic_' + name, src, dependencies: [wear_dep, m_dep])
  test('elastic_' + name, exe, env: test_env, suite: 'plugins', timeout: 60,
    depends: elastic_depends)
endforeach
