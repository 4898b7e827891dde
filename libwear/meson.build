wear_inc = include_directories('include')

conf = configuration_data()
conf.set_quoted('WEAR_VERSION', meson.project_version())
conf.set_quoted('WEAR_KNOWN_UNBUILT', ';'.join(unbuilt_text))
# Install locations, used when WEAR_PLUGIN_PATH / WEAR_DATA_PATH do not name a directory.  In a
# wheel they are relative to the directory holding libwear.so (found with dladdr).
if wheel
  conf.set_quoted('WEAR_PLUGIN_DIR', 'plugins')
  conf.set_quoted('WEAR_DATA_DIR', 'data')
  conf.set('WEAR_DIRS_RELATIVE', 1)
else
  conf.set_quoted('WEAR_PLUGIN_DIR', get_option('prefix') / plugin_install_dir)
  conf.set_quoted('WEAR_DATA_DIR', get_option('prefix') / data_install_dir)
  conf.set('WEAR_DIRS_RELATIVE', 0)
endif
config_h = configure_file(output: 'wear_config.h', configuration: conf)

wear_sources = files(
  'src/error.c',
  'src/util.c',
  'src/ctx.c',
  'src/plugin_loader.c',
  'src/mesh.c',
  'src/mesh_generate.c',
  'src/mesh_quality.c',
  'src/field.c',
  'src/geometry.c',
  'src/particles.c',
  'src/surface.c',
  'src/material.c',
  'src/toml_lite.c',
  'src/effect.c',
  'src/scene.c',
  'src/io_hdf5.c',
  'src/xdmf.c',
)

# A wheel cannot hold the libwear.so.0 symlink chain: no soname version there.
wear_version_kw = wheel ? {} : {'version': meson.project_version()}
libwear = shared_library('wear', wear_sources, config_h,
  include_directories: [wear_inc, include_directories('src')],
  dependencies: [m_dep, dl_dep, hdf5_dep],
  gnu_symbol_visibility: 'default',
  kwargs: wear_version_kw,
  install: true,
  install_dir: lib_install_dir,
  install_rpath: wheel ? '$ORIGIN' : '')

wear_dep = declare_dependency(link_with: libwear, include_directories: wear_inc,
  dependencies: [m_dep])

if not wheel
  install_headers('include/wear/wear.h', 'include/wear/plugin.h', subdir: 'wear')
  pkg = import('pkgconfig')
  pkg.generate(libwear, name: 'wear', description: 'libwear: tool wear over a service life',
    subdirs: [], filebase: 'wear',
    variables: ['plugindir=${prefix}/' + plugin_install_dir])
endif
