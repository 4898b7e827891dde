# Remeshing with CGAL 5.5 (header-only, found through its CMake config at the top level as
# cgal_dep).  CGAL's meshing packages are GPL-3.0-or-later, so this module is, and the core does
# not link it.  CGAL stays in two translation units (each takes minutes to compile); the rest is
# plain C.  CGAL needs -frounding-math (interval arithmetic) and C++17.
remesh_srcs = files('remesh.c', 'transfer.c', 'cgal_surface.cpp', 'cgal_volume.cpp')
wear_plugin_remesh = shared_module('wear-remesh', remesh_srcs,
  name_prefix: '',
  dependencies: [wear_dep, cgal_dep, m_dep],
  cpp_args: ['-frounding-math'],
  override_options: ['cpp_std=c++17'],
  install: true,
  install_dir: plugin_install_dir,
  install_rpath: plugin_kwargs['install_rpath'])
