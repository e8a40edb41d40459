# The Python module: `import eocal` (python/README.md, docs/python.md). The
# package python/eocal/ (its __init__.py, type stubs) with the compiled
# _eocal beside it, in build/python/eocal for the tests and installed into
# the interpreter's site-packages under the prefix.
# NO_EXTRAS: no link-time optimisation of the whole library into the module
# (minutes of serial linking for nothing measurable: the work is in the
# library, compiled -O2 already).
pybind11_add_module(_eocal MODULE NO_EXTRAS module.cc calibrate.cc simulate.cc run.cc)
target_link_libraries(_eocal PRIVATE eocal_commands eocal::io eocal::calib OpenSSL::Crypto eocal_warnings)
set(EOCAL_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/eocal)
set_target_properties(_eocal PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${EOCAL_PYTHON_PACKAGE_DIR})
set(package_files eocal/__init__.py eocal/__init__.pyi eocal/py.typed)
foreach(f ${package_files})
  configure_file(${f} ${CMAKE_BINARY_DIR}/python/${f} COPYONLY)
endforeach()

# site-packages relative to the prefix, as the interpreter lays it out
# (lib/python3.X/site-packages).
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
          "import os, sysconfig; print(os.path.relpath(sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '/p', 'base': '/p'}), '/p'))"
  OUTPUT_VARIABLE default_python_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
set(EOCAL_PYTHON_INSTALL_DIR ${default_python_dir} CACHE STRING
    "Where cmake --install puts the eocal package, relative to the prefix")
install(TARGETS _eocal LIBRARY DESTINATION ${EOCAL_PYTHON_INSTALL_DIR}/eocal)
install(FILES ${package_files} DESTINATION ${EOCAL_PYTHON_INSTALL_DIR}/eocal)
