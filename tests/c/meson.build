subdir('plugins')

core_tests = {
  'error': 'test_error.c',
  'ctx_plugins': 'test_ctx_plugins.c',
  'mesh': 'test_mesh.c',
  'field_particles': 'test_field_particles.c',
  'material': 'test_material.c',
  'scene': 'test_scene.c',
  'hdf5': 'test_hdf5.c',
  'checkpoint_kill': 'test_checkpoint_kill.c',
  'geometry': 'test_geometry.c',
  'surface_replace': 'test_surface_replace.c',
}
foreach name, src : core_tests
  exe = executable('test_' + name, src,
    dependencies: [wear_dep, hdf5_dep],
    include_directories: include_directories('../../libwear/src'),
    c_args: ['-DWEAR_TEST_DATA="' + meson.project_source_root() / 'tests' / 'data' + '"'])
  test(name, exe, env: test_env, suite: 'core', timeout: 120,
    depends: [test_plugin_targets])
endforeach

# A C program outside the tree, built against the installed library with pkg-config.
if not wheel
  test('external_pkgconfig', find_program('test_external_pkgconfig.sh'),
    args: [meson.project_build_root(), meson.current_source_dir() / 'external_program.c'],
    env: test_env, suite: 'install', timeout: 300, is_parallel: false)
endif

# Physics plugins bring their own tests: tests/c/plugins_<name>/meson.build, included when the
# plugin is built (variables: test_env, wear_dep and the plugin's own, see plugins/<name>/).
foreach name, why : known_plugins
  if why == 'built' and fs.exists('plugins_' + name / 'meson.build')
    subdir('plugins_' + name)
  endif
endforeach
