# Tests of the archard plugin through the public scene API (suite 'plugins'): the DEM's
# per-triangle contact fields are prescribed, not computed.  Deterministic, each case < 1 s.
test_archard = executable('test_archard', 'test_archard.c', dependencies: [wear_dep, m_dep])
foreach what : ['block', 'volume', 'band', 'through', 'hardness', 'steps', 'choteborsky',
                'rigid', 'checkpoint']
  test('archard_' + what, test_archard, args: [what], env: test_env, suite: 'plugins',
    timeout: 60, depends: [wear_plugin_archard, wear_plugin_decay])
endforeach
# The sphere scar law: a contact model on the ball's mesh writes the fields per window
# (scar_model.h); three meshes, a few seconds.
test_archard_scar = executable('test_archard_scar', 'test_archard_scar.c',
  dependencies: [wear_dep, m_dep])
test('archard_scar', test_archard_scar, env: test_env, suite: 'plugins', timeout: 120,
  depends: [wear_plugin_archard])
# A step that would invert a triangle, collapse a tet or make the surface intersect itself is
# shrunk, not taken; none short enough right after a remesh stops the run (remeshed).
test_archard_shrink = executable('test_archard_shrink', 'test_archard_shrink.c',
  dependencies: [wear_dep, m_dep])
foreach what : ['corner', 'tet', 'plate', 'tangle', 'remeshed']
  test('archard_shrink_' + what, test_archard_shrink, args: [what], env: test_env,
    suite: 'plugins', timeout: 60, depends: [wear_plugin_archard])
endforeach
# Coupled to the real DEM: cycle jumping over DEM windows on a bed of ~230 spheres (~3 s of CPU).
if is_variable('wear_plugin_dem')
  test_archard_dem = executable('test_archard_dem', 'test_archard_dem.c',
    dependencies: [wear_dep, m_dep])
  test('archard_dem', test_archard_dem, env: test_env, suite: 'plugins', timeout: 120,
    depends: [wear_plugin_archard, wear_plugin_dem])
endif
