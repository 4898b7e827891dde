# Tests of the snapshot plugin through the public scene API (suite 'plugins'); they read the
# files back with HDF5's C API.  Each runs in well under 10 s.
snapshot_tests = {
  'series': 'test_snapshot_series.c',
  'restart': 'test_snapshot_restart.c',
  'stale_temporaries': 'test_stale_temporaries.c',
  'file_meta': 'test_file_meta.c',
}
foreach name, src : snapshot_tests
  if not fs.exists(src)
    continue
  endif
  exe = executable('test_snapshot_' + name, src, dependencies: [wear_dep, m_dep, hdf5_dep])
  test('snapshot_' + name, exe, env: test_env, suite: 'plugins', timeout: 60,
    depends: [wear_plugin_snapshot, wear_plugin_decay])
endforeach
