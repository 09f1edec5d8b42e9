# SPDX-License-Identifier: BSD-3-Clause
# The package `scanfeat` in build/python (importable with PYTHONPATH=build/python) and its
# installation into the interpreter's site-packages.
pybind11_add_module(_scanfeat NO_EXTRAS src/module.cpp)  # no LTO: a faster link
target_link_libraries(_scanfeat PRIVATE scanfeat_core scanfeat_io scanfeat_slam yaml-cpp)
if(SCANFEAT_HAVE_VISUALIZATION)
  target_link_libraries(_scanfeat PRIVATE scanfeat_visualization ${VTK_LIBRARIES})
  target_compile_definitions(_scanfeat PRIVATE SCANFEAT_PYTHON_RENDER)
  vtk_module_autoinit(TARGETS _scanfeat MODULES ${VTK_LIBRARIES})
endif()
set(pkg ${CMAKE_BINARY_DIR}/python/scanfeat)
set_target_properties(_scanfeat PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${pkg})
set(py_files __init__.py __init__.pyi py.typed)
foreach(f ${py_files})
  configure_file(scanfeat/${f} ${pkg}/${f} COPYONLY)
endforeach()
if(NOT DEFINED SCANFEAT_PYTHON_INSTALL_DIR)
  # The interpreter's site-packages directory under the install prefix (Debian:
  # lib/python3.11/dist-packages under /usr/local), relative to the prefix.
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
            "import os, site, sys; p = os.path.abspath(sys.argv[1]); d = [s for s in site.getsitepackages() if s.startswith(p + os.sep)]; print(os.path.relpath(d[0], p) if d else 'lib/python%d.%d/site-packages' % sys.version_info[:2])"
            ${CMAKE_INSTALL_PREFIX}
    OUTPUT_VARIABLE SCANFEAT_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
install(TARGETS _scanfeat LIBRARY DESTINATION ${SCANFEAT_PYTHON_INSTALL_DIR}/scanfeat)
foreach(f ${py_files})
  install(FILES scanfeat/${f} DESTINATION ${SCANFEAT_PYTHON_INSTALL_DIR}/scanfeat)
endforeach()
