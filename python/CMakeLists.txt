# The Python module creepkit (docs/python.md): a pybind11 binding of libanalysis and io, with the static
# libraries linked in. Built into <build>/python/creepkit/ (put <build>/python on PYTHONPATH); installed by
# `cmake --install` into CREEPKIT_PYTHON_INSTALL_DIR under the prefix.
if(CREEPKIT_SANITIZE OR CREEPKIT_FUZZ)
  message(STATUS "creepkit Python module: not built with the sanitizers (an instrumented module cannot load "
                 "into an uninstrumented python3)")
  return()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.10 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "creepkit Python module: skipped, pybind11 or the Python headers are missing (Debian: "
                 "pybind11-dev python3-pybind11 python3-dev; scripts/install-deps.sh installs them)")
  return()
endif()

# The module links the static libraries into a shared object: their code must be position-independent. Set on
# the four libraries only (not CMAKE_POSITION_INDEPENDENT_CODE): the programs keep -fPIE, which their
# precompiled headers are built with.
set_target_properties(creepkit_types creepkit_core creepkit_io creepkit_analysis PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation of the binding (the libraries it calls are already -O3).
pybind11_add_module(creepkit_python MODULE NO_EXTRAS ${_src})
target_link_libraries(creepkit_python PRIVATE creepkit::io creepkit::analysis creepkit_version creepkit_warnings)
set_target_properties(creepkit_python PROPERTIES OUTPUT_NAME _creepkit
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/creepkit)
# The pure-Python part of the package beside the extension, so that <build>/python is importable as is.
file(GLOB _py CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/creepkit/*.py)
foreach(_f IN LISTS _py)
  get_filename_component(_n ${_f} NAME)
  configure_file(${_f} ${CMAKE_CURRENT_BINARY_DIR}/creepkit/${_n} COPYONLY)
endforeach()
set(CREEPKIT_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)

# Where the interpreter looks under a prefix: Debian's python3 reads <prefix>/lib/python3.X/dist-packages for
# /usr/local (and /usr; a venv made with --system-site-packages sees both), other builds site-packages.
set(_pyver "python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}")
if(Python3_SITEARCH MATCHES "dist-packages$")
  set(_site "lib/${_pyver}/dist-packages")
else()
  set(_site "lib/${_pyver}/site-packages")
endif()
set(CREEPKIT_PYTHON_INSTALL_DIR "${_site}" CACHE STRING "Where `cmake --install` puts the creepkit package, relative to the prefix")
install(TARGETS creepkit_python LIBRARY DESTINATION ${CREEPKIT_PYTHON_INSTALL_DIR}/creepkit)
install(FILES ${_py} DESTINATION ${CREEPKIT_PYTHON_INSTALL_DIR}/creepkit)
