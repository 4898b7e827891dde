# archard: wear laws on the tool surface, node recession, wear-step control over distance.
# No external dependency.
archard_srcs = files('archard.c', 'laws.c', 'recession.c', 'stepping.c', 'measures.c')
wear_plugin_archard = shared_module('wear-archard', archard_srcs,
  name_prefix: '',
  dependencies: [wear_dep, m_dep],
  install: true,
  install_dir: plugin_install_dir,
  install_rpath: plugin_kwargs['install_rpath'])
