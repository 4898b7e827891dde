# Each plugin is a shared_module wear-<name>.so linked against the core.
plugin_kwargs = {
  'name_prefix': '',
  'dependencies': [wear_dep],
  'install': true,
  'install_dir': plugin_install_dir,
  'install_rpath': wheel ? '$ORIGIN/..' : get_option('prefix') / get_option('libdir'),
}
plugin_build_dirs = []
foreach name : ['probe', 'fill', 'decay', 'snapshot']
  subdir(name)
  plugin_build_dirs += meson.current_build_dir() / name
endforeach
foreach name, why : known_plugins
  if why == 'built' and name not in ['probe', 'fill', 'decay', 'snapshot']
    subdir(name)
    plugin_build_dirs += meson.current_build_dir() / name
  endif
endforeach
