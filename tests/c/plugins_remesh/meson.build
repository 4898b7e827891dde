# Tests of the remesh plugin (CGAL), through the public scene API (suite 'plugins').  Each runs
# in well under 30 s of CPU (remesh_cases, the longest, 11 s: 50 s of wall time at a load of 16,
# hence the timeout); all are deterministic (fixed meshes, fixed seed).
remesh_tests = {
  'transfer': 'test_remesh_transfer.c',
  'geometry': 'test_remesh_geometry.c',
  'cases': 'test_remesh_cases.c',
  'wear_loop': 'test_remesh_wear_loop.c',
  'retry': 'test_remesh_retry.c',
  'params': 'test_remesh_params.c',
  'caps': 'test_remesh_caps.c',
}
foreach name, src : remesh_tests
  if not fs.exists(src)
    continue
  endif
  exe = executable('test_remesh_' + name, src, dependencies: [wear_dep, m_dep])
  test('remesh_' + name, exe, env: test_env, suite: 'plugins', timeout: 120,
    depends: known_plugins.get('archard', '') == 'built' ? [wear_plugin_remesh, wear_plugin_archard]
                                                       : [wear_plugin_remesh])
endforeach
# Internal entry points of the Mesh_3 unit (remesh.h), driven with hand-made meshes: the
# boundary-node snap's undo and the refusal of a boundary off the surface (no surface input
# made Mesh_3 reach either; see the files), and the check for triangles the surface remesh
# folded (met at 4 mm on the worn chisel, a study of seconds, not a test).  They link the Mesh_3 static library directly.
foreach name, src : {'snap': 'test_remesh_snap.c', 'kept_cells': 'test_remesh_kept_cells.c',
                      'flip': 'test_remesh_flip.c'}
  exe = executable('test_remesh_' + name, src, dependencies: [cgal_mesh3_dep, m_dep])
  test('remesh_' + name, exe, suite: 'plugins', timeout: 30)
endforeach
