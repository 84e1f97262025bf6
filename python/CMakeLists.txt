# SPDX-License-Identifier: MIT
# `import volsig` (docs/PYTHON.md): the pybind11 extension `volsig._core` and the package
# around it, laid out in ${CMAKE_BINARY_DIR}/python so that PYTHONPATH=build/python works
# without installing; `cmake --install` copies the same folder into site-packages.

set(VOLSIG_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/volsig)

# NO_EXTRAS: no link-time optimisation or stripping, which would re-optimise the whole
# static library at every link (minutes on 2 cores) for no measured gain.
pybind11_add_module(volsig_python MODULE NO_EXTRAS
  src/module.cpp
  src/arrays.cpp
  src/dataset.cpp
  src/statistics.cpp
  src/transfer.cpp
  src/rendering.cpp
  src/session.cpp
)
set_target_properties(volsig_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${VOLSIG_PYTHON_DIR})
target_include_directories(volsig_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(volsig_python PRIVATE volsig_session volsig_registry volsig_tf
  volsig_picture volsig_io volsig_warnings)

# The pure-Python part of the package, copied beside the extension.
set(VOLSIG_PYTHON_FILES __init__.py py.typed)
foreach(f ${VOLSIG_PYTHON_FILES})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/volsig/${f} ${VOLSIG_PYTHON_DIR}/${f} COPYONLY)
endforeach()

# Type stubs, generated from the built module's own signatures and docstrings (which the
# registry writes), so they never drift from the code.
add_custom_command(TARGET volsig_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
          ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/stubgen.py ${VOLSIG_PYTHON_DIR}/_core.pyi
  COMMENT "Writing volsig/_core.pyi"
  VERBATIM)

set(VOLSIG_PYTHON_INSTALL_DIR
  "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
  CACHE STRING "Where `cmake --install` puts the volsig package, under the prefix")
install(TARGETS volsig_python LIBRARY DESTINATION ${VOLSIG_PYTHON_INSTALL_DIR}/volsig)
install(FILES ${VOLSIG_PYTHON_DIR}/__init__.py ${VOLSIG_PYTHON_DIR}/py.typed
  ${VOLSIG_PYTHON_DIR}/_core.pyi DESTINATION ${VOLSIG_PYTHON_INSTALL_DIR}/volsig)
