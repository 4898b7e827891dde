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
# all 41 points, ~275 s of CPU in all (measured at load 11-15), in parts that run side by side,
# each ~35 s of CPU (docs/geometry.md)
brs_design_parts = 8
brs_design = executable('test_geometry_brs_design', 'test_geometry_brs_design.c',
  dependencies: [wear_dep, m_dep])
foreach k : range(1, brs_design_parts + 1)
  test('geometry_brs_design_@0@of@1@'.format(k, brs_design_parts), brs_design,
    args: [k.to_string(), brs_design_parts.to_string()], env: test_env, suite: 'plugins',
    is_parallel: true, timeout: 600, depends: [wear_plugin_geometry])
endforeach
