# Remeshing with CGAL 5.5 (header-only, found through its CMake config at the top level as
# cgal_dep).  CGAL's meshing packages are GPL-3.0-or-later, so this module is, and the core does
# not link it.  CGAL stays in two translation units (each takes minutes to compile); the rest is
# plain C.  CGAL needs -frounding-math (interval arithmetic) and C++17.
# The Mesh_3 translation unit is a static library so that the geometry plugin (tool builders)
# tetrahedralises with the same code without compiling it twice.  Its C interface is remesh.h.
cgal_mesh3_lib = static_library('wear-cgal-mesh3', 'cgal_volume.cpp',
  dependencies: [wear_dep, cgal_dep, m_dep],
  cpp_args: ['-frounding-math'],
  override_options: ['cpp_std=c++17'],
  pic: true)
cgal_mesh3_dep = declare_dependency(link_with: cgal_mesh3_lib,
  include_directories: include_directories('.'))
remesh_srcs = files('remesh.c', 'transfer.c', 'conserve.c', 'surface_transfer.c', 'cgal_surface.cpp')
wear_plugin_remesh = shared_module('wear-remesh', remesh_srcs,
  name_prefix: '',
  dependencies: [wear_dep, cgal_dep, m_dep, cgal_mesh3_dep],
  cpp_args: ['-frounding-math'],
  override_options: ['cpp_std=c++17'],
  install: true,
  install_dir: plugin_install_dir,
  install_rpath: plugin_kwargs['install_rpath'])
