# DEM: Hertz-Mindlin (no slip) spheres with rolling friction, plane walls and moving triangle
# surfaces.  No external dependency.
dem_srcs = files('dem.c', 'props.c', 'timestep.c', 'contact_hertz.c', 'rolling.c',
  'neighbour_cells.c', 'contact_history.c', 'walls.c', 'mesh_contact.c', 'integrate.c',
  'forces.c', 'sleep.c', 'history_io.c', 'phase_timers.c')
wear_plugin_dem = shared_module('wear-dem', dem_srcs,
  name_prefix: '',
  dependencies: [wear_dep, m_dep, dependency('openmp', required: false)],
  install: true,
  install_dir: plugin_install_dir,
  install_rpath: plugin_kwargs['install_rpath'])
