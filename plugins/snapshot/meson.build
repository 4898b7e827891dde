# snapshot: particle and surface snapshots (HDF5 files + one XDMF time series for ParaView).
# Links HDF5 itself: the core's writer is private to the library.
wear_plugin_snapshot = shared_module('wear-snapshot', 'snapshot.c', 'snapshot_h5.c',
  'snapshot_xdmf.c',
  name_prefix: '',
  dependencies: [wear_dep, m_dep, hdf5_dep],
  install: true,
  install_dir: plugin_install_dir,
  install_rpath: plugin_kwargs['install_rpath'])
