# Tests of the DEM plugin through the public scene API (suite 'plugins').  Deterministic (no
# random numbers but a fixed LCG), each well under 30 s on two shared cores.
dem_tests = {
  'impact': 'test_dem_impact.c',
  'timestep': 'test_dem_timestep.c',
  'friction': 'test_dem_friction.c',
  'momentum': 'test_dem_momentum.c',
  'mesh': 'test_dem_mesh.c',
  'tool': 'test_dem_tool.c',
  'hard': 'test_dem_hard.c',
  'bin_contact_force': 'test_dem_bin_contact_force.c',
  'window_sleep': 'test_dem_window_sleep.c',
  'epsd': 'test_dem_epsd.c',
  'threads': 'test_dem_threads.c',
  'sleep_threads': 'test_dem_sleep_threads.c',
  'surface_threads': 'test_dem_surface_threads.c',
  'threads_limit': 'test_dem_threads_limit.c',
  'rebuild_threads': 'test_dem_rebuild_threads.c',
}
foreach name, src : dem_tests
  if not fs.exists(src)
    continue
  endif
  exe = executable('test_dem_' + name, src, dependencies: [wear_dep, m_dep])
  test('dem_' + name, exe, env: test_env, suite: 'plugins', timeout: 60,
    depends: [wear_plugin_dem])
endforeach
