project('libwear', 'c',
  version: '0.1.0',
  license: 'MIT',
  meson_version: '>= 1.1.0',
  default_options: ['c_std=c11', 'warning_level=2', 'buildtype=debugoptimized'])

cc = meson.get_compiler('c')
add_project_arguments('-D_POSIX_C_SOURCE=200809L', '-D_DEFAULT_SOURCE', language: 'c')
wheel = get_option('wheel')
if get_option('fuzz')
  # coverage feedback from the library too, not only from the fuzz drivers
  add_project_arguments('-fsanitize=fuzzer-no-link', language: 'c')
  add_project_link_arguments('-fsanitize=fuzzer-no-link', language: 'c')
endif

# ---- core dependencies ----------------------------------------------------------------------
m_dep = cc.find_library('m', required: false)
dl_dep = cc.find_library('dl', required: false)
# hdf5-serial first: on Debian plain 'hdf5' resolves to the OpenMPI build when both exist.
hdf5_dep = dependency('hdf5-serial', required: false)
if not hdf5_dep.found()
  hdf5_dep = dependency('hdf5', language: 'c', required: true)
endif

# ---- plugin dependencies (each a feature option) ----------------------------------------------
sundials_dep = dependency('SUNDIALS', method: 'cmake',
  modules: ['SUNDIALS::ida', 'SUNDIALS::nvecserial', 'SUNDIALS::sunlinsolklu',
            'SUNDIALS::sunmatrixsparse'],
  required: get_option('quench'))
cholmod_lib = cc.find_library('cholmod', required: get_option('elastic'))
cholmod_ok = cholmod_lib.found() and cc.has_header('suitesparse/cholmod.h')
cgal_found = false
if not get_option('remesh').disabled()
  if add_languages('cpp', required: get_option('remesh'), native: false)
    cgal_dep = dependency('CGAL', method: 'cmake', required: get_option('remesh'))
    cgal_found = cgal_dep.found()
  endif
endif

# Where things go.  In a wheel everything lives inside the pywear package so that the
# library, its plugins and its data travel together ($ORIGIN rpaths, no system paths).
py_mod = import('python')
# The Python that runs meson (the .venv's, from tools/setup.sh): a name looked up on PATH would
# change with whoever regenerates the build.
py = py_mod.find_installation(required: get_option('python'))
if wheel
  pkg_dir = py.get_install_dir(pure: false) / 'pywear'
  lib_install_dir = pkg_dir
  plugin_install_dir = pkg_dir / 'plugins'
  data_install_dir = pkg_dir / 'data'
else
  lib_install_dir = get_option('libdir')
  plugin_install_dir = get_option('libdir') / 'wear' / 'plugins'
  data_install_dir = get_option('datadir') / 'wear'
endif

# The plan: which plugins this build makes, and for the others why not.  The core carries the
# reasons so that asking for a plugin left out answers "not built: ..." instead of "unknown".
fs = import('fs')
plugin_deps_found = {
  'quench': [sundials_dep.found(), '-Dquench=enabled (needs SUNDIALS IDA with KLU, through CMake)'],
  'elastic': [cholmod_ok, '-Delastic=enabled (needs libsuitesparse-dev: CHOLMOD)'],
  'dem': [not get_option('dem').disabled(), '-Ddem=enabled'],
  'archard': [not get_option('archard').disabled(), '-Darchard=enabled'],
  'remesh': [cgal_found, '-Dremesh=enabled (needs libcgal-dev and a C++17 compiler)'],
  # tool builders and mesh import; links the remesh plugin's Mesh_3 library, so it comes after
  'geometry': [cgal_found and not get_option('geometry').disabled(),
               '-Dgeometry=enabled -Dremesh=enabled (needs libcgal-dev and a C++17 compiler)'],
}
plugin_issue = {'quench': 3, 'elastic': 4, 'dem': 5, 'archard': 6, 'remesh': 7, 'geometry': 7}
known_plugins = {'probe': 'built', 'fill': 'built', 'decay': 'built', 'snapshot': 'built'}
unbuilt_text = []
foreach name, found_how : plugin_deps_found
  if not fs.exists('plugins' / name / 'meson.build')
    why = 'not built: not implemented in libwear @0@ yet (issue #@1@)'.format(
      meson.project_version(), plugin_issue[name])
  elif not found_how[0]
    why = 'not built: enable with ' + found_how[1]
  else
    why = 'built'
  endif
  known_plugins += {name: why}
  if why != 'built'
    unbuilt_text += name + '=' + why
  endif
endforeach

subdir('libwear')
subdir('plugins')
if py.found()
  subdir('pywear')
endif
subdir('tests')
if get_option('fuzz')
  subdir('fuzz')
endif

install_subdir('data', install_dir: data_install_dir, strip_directory: true,
  exclude_directories: ['scenes/__pycache__'])

summary({'HDF5': hdf5_dep.found(),
         'SUNDIALS (quench)': sundials_dep.found(),
         'CHOLMOD (elastic)': cholmod_ok,
         'CGAL (remesh)': cgal_found,
         'Python extension': py.found()}, section: 'Dependencies')
summary(known_plugins, section: 'Plugins')
