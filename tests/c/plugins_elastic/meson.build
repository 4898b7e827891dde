# Tests of the elasticity plugin, through the public scene API (suite 'plugins').  Each runs in
# well under 60 s on two shared cores; all are deterministic (no random numbers, fixed meshes).
elastic_tests = {
  'patch': 'test_elastic_patch.c',
  'accuracy': 'test_elastic_accuracy.c',
  'cases': 'test_elastic_cases.c',
  'surface': 'test_elastic_surface.c',
}
foreach name, src : elastic_tests
  if not fs.exists(src)
    continue
  endif
  exe = executable('test_elastic_' + name, src, dependencies: [wear_dep, m_dep])
  test('elastic_' + name, exe, env: test_env, suite: 'plugins', timeout: 60,
    depends: [wear_plugin_elastic, wear_plugin_decay])
endforeach
