# pywear: the cffi extension (out-of-line API mode, generated here, nothing built at import)
# and the package's Python files.  The build directory itself is an importable package:
# <build>/pywear/ holds the extension and a copy of every .py file, so tests run with
# PYTHONPATH=<build root>.
pywear_fs = import('fs')

pywear_py_files = [
  '__init__.py',
  '__main__.py',
  '_context.py',
  'cli.py',
  'dem.py',
  'errors.py',
  'field.py',
  'geometry.py',
  'materials.py',
  'mesh.py',
  'particles.py',
  'quench.py',
  'registry.py',
  'scene.py',
  'scenefile.py',
  'wear.py',
  'surface.py',
]

pywear_cffi_c = custom_target('pywear-cffi-source',
  input: ['_ffi_build.py', '../libwear/include/wear/wear.h'],
  output: '_wear_cffi.c',
  command: [py, '@INPUT0@', '@INPUT1@', '@OUTPUT@'])

pywear_ext = py.extension_module('_wear_cffi', pywear_cffi_c,
  dependencies: [wear_dep, py.dependency()],
  install: true,
  subdir: 'pywear',
  install_rpath: wheel ? '$ORIGIN' : get_option('prefix') / get_option('libdir'))

py.install_sources(pywear_py_files, subdir: 'pywear', pure: false)

pywear_py_copies = []
foreach f : pywear_py_files
  pywear_py_copies += pywear_fs.copyfile(f)
endforeach
