# pytest against the build tree: <build>/pywear is the package (extension + copied .py files).
py_test_env = test_env
py_test_env.prepend('PYTHONPATH', meson.project_build_root())
test('pytest', py,
  args: ['-m', 'pytest', '-q', '-p', 'no:cacheprovider', meson.current_source_dir()],
  env: py_test_env,
  suite: 'python',
  timeout: 600,
  depends: [pywear_ext, pywear_py_copies, wear_plugin_probe, wear_plugin_fill, wear_plugin_decay])
