# Linear elasticity with CHOLMOD (SuiteSparse 5.12 on Debian 12 has no pkg-config file: the
# top level finds the library and checks suitesparse/cholmod.h).  Debian's CHOLMOD includes
# GPL-2.0-or-later modules (Supernodal), so the module's descriptor says so.
elastic_srcs = files('elastic.c', 'fe_elastic.c', 'loads.c', 'recovery.c', 'solver_cholmod.c',
  'surface_load.c')
wear_plugin_elastic = shared_module('wear-elastic', elastic_srcs,
  name_prefix: '',
  dependencies: [wear_dep, cholmod_lib, m_dep],
  install: true,
  install_dir: plugin_install_dir,
  install_rpath: plugin_kwargs['install_rpath'])
