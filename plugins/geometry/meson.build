# Tool geometry (CGAL 5.5, header-only, cgal_dep from the top level): the builders and the
# effect are C; CGAL stays in one translation unit here (corefinement, checks, import; minutes
# to compile) and the remesh plugin's Mesh_3 library, linked statically (cgal_mesh3_dep), so
# the tetrahedralisation is the same code as remesh's.  GPL-3.0-or-later like remesh.
wear_plugin_geometry = shared_module('wear-geometry',
  files('geometry.c', 'builders.c', 'cgal_geometry.cpp'),
  name_prefix: '',
  dependencies: [wear_dep, cgal_dep, m_dep, cgal_mesh3_dep],
  cpp_args: ['-frounding-math'],
  override_options: ['cpp_std=c++17'],
  install: true,
  install_dir: plugin_install_dir,
  install_rpath: plugin_kwargs['install_rpath'])
