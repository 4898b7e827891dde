# Tests of the geometry plugin (CGAL), through the public scene API (suite 'plugins').  All
# deterministic (fixed dimensions, fixed seed); each stays under 40 s of CPU.
geometry_tests = {
  'chisel': 'test_geometry_chisel.c',
  'sweep': 'test_geometry_sweep.c',
  'import': 'test_geometry_import.c',
  'brs_mesh': 'test_geometry_brs_mesh.c',
}
foreach name, src : geometry_tests
  if not fs.exists(src)
    continue
  endif
  exe = executable('test_geometry_' + name, src, dependencies: [wear_dep, m_dep])
  test('geometry_' + name, exe, env: test_env, suite: 'plugins',
    timeout: name == 'brs_mesh' ? 180 : 120,
    depends: [wear_plugin_geometry])
endforeach

# Seed 001's Box-Behnken design and the corners of its factor box tetrahedralised and checked:
# the 32 of the 41 points that fit the suite's 150 s of CPU, in parts that run side by side,
# each ~36 s of CPU (docs/geometry.md), 2.5 min of wall time at load 12; the other 9:
# test_geometry_brs_design rest
brs_design_parts = 4
brs_design = executable('test_geometry_brs_design', 'test_geometry_brs_design.c',
  dependencies: [wear_dep, m_dep])
foreach k : range(1, brs_design_parts + 1)
  test('geometry_brs_design_@0@of@1@'.format(k, brs_design_parts), brs_design,
    args: [k.to_string(), brs_design_parts.to_string()], env: test_env, suite: 'plugins',
    is_parallel: true, timeout: 300, depends: [wear_plugin_geometry])
endforeach
