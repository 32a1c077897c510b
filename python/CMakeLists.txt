# The Python module `colloco` (pybind11): build/python/colloco/ is an importable package
# (PYTHONPATH=build/python), with the extension _colloco*.so next to __init__.py.
# Debian's interpreter is the one python3-numpy and python3-pytest are installed for; another
# can be chosen with -DPython_EXECUTABLE=...
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the module")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(COLLOCO_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/colloco)
# NO_EXTRAS: no link-time optimization (the libraries are not built for it) and no stripping
pybind11_add_module(_colloco NO_EXTRAS module.cpp)
target_link_libraries(_colloco PRIVATE colloco::run colloco::scenarios colloco::mujoco_bridge
  colloco::optimizer)
set_target_properties(_colloco PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${COLLOCO_PYTHON_DIR})
target_compile_definitions(_colloco PRIVATE COLLOCO_VERSION="${PROJECT_VERSION}")
configure_file(colloco/__init__.py ${COLLOCO_PYTHON_DIR}/__init__.py COPYONLY)

set(COLLOCO_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/colloco CACHE PATH
  "Where `cmake --install` puts the Python package (relative to the prefix)")
install(TARGETS _colloco LIBRARY DESTINATION ${COLLOCO_PYTHON_INSTALL_DIR})
install(FILES colloco/__init__.py DESTINATION ${COLLOCO_PYTHON_INSTALL_DIR})
