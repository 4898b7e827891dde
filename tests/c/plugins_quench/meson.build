# Tests of the quench plugin (suite 'plugins'): formulas compiled in, the rest through the
# public scene API with the 'quench' effect.
quench_src_dir = meson.project_source_root() / 'plugins' / 'quench'
test_quench_formulas = executable('test_quench_formulas', 'test_quench_formulas.c',
  quench_src_dir / 'metallurgy.c', quench_src_dir / 'hardness.c', quench_src_dir / 'props.c',
  include_directories: include_directories('../../../plugins/quench'),
  dependencies: [m_dep])
test('quench_formulas', test_quench_formulas, env: test_env, suite: 'plugins', timeout: 60)

test_quench_scene = executable('test_quench_scene', 'test_quench_scene.c',
  dependencies: [wear_dep, m_dep])
foreach what : ['robin', 'energy', 'phases', 'hard', 'params', 'checkpoint', 'jominy']
  test('quench_' + what, test_quench_scene, args: [what], env: test_env, suite: 'plugins',
    timeout: 300, depends: [wear_plugin_quench]) # a guard: the machine is shared
endforeach
