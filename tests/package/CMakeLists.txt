# creepkit as a CMake package and as a subproject (docs/cmake-package.md), label "install": this build
# installed into a prefix under the build directory, the example consumer and an analysis-only consumer
# built against it, and a parent project that adds the source tree. The consumers are small programs built
# in fresh directories with this build's compilers; creepkit itself is not rebuilt.
# Not in a sanitizer or fuzz build: a consumer would need their flags to link the instrumented libraries.
if(CREEPKIT_SANITIZE OR CREEPKIT_FUZZ OR NOT CREEPKIT_INSTALL OR NOT CREEPKIT_BUILD_APPS)
  return()
endif()
set(_work ${CMAKE_CURRENT_BINARY_DIR})
set(_prefix ${_work}/prefix)
set(_check /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_package.py --cmake ${CMAKE_COMMAND}
    --generator ${CMAKE_GENERATOR} --cxx ${CMAKE_CXX_COMPILER} --cc ${CMAKE_C_COMPILER})
if(CMAKE_CXX_COMPILER_LAUNCHER)
  list(APPEND _check --launcher ${CMAKE_CXX_COMPILER_LAUNCHER})
endif()

add_test(NAME package_install_has_config_targets_headers_libraries_programs
         COMMAND ${_check} install ${PROJECT_BINARY_DIR} ${_prefix})
set_tests_properties(package_install_has_config_targets_headers_libraries_programs PROPERTIES
                     FIXTURES_SETUP creepkit_installed)
# A 24-grain LAMMPS trajectory of a sheared triclinic box (tests/data/foreign/README.md), frames 0 and 10.
add_test(NAME package_consumer_mean_D2_equals_creepkit_analyze
         COMMAND ${_check} consumer ${_prefix} ${_work}/consumer
                 ${PROJECT_SOURCE_DIR}/tests/data/foreign/lammps_tri_wrapped.dump 0 10 1.8)
add_test(NAME package_analysis_component_needs_no_hdf5_boost_json
         COMMAND ${_check} analysis-only ${_prefix} ${_work}/analysis_only)
set_tests_properties(package_consumer_mean_D2_equals_creepkit_analyze
                     package_analysis_component_needs_no_hdf5_boost_json
                     PROPERTIES FIXTURES_REQUIRED creepkit_installed)
foreach(_io IN ITEMS io no-io)
  add_test(NAME subproject_${_io}_leaves_parent_build_type_warnings_tests_alone
           COMMAND ${_check} subproject ${_work}/subproject --${_io})
  set_tests_properties(subproject_${_io}_leaves_parent_build_type_warnings_tests_alone PROPERTIES LABELS install)
endforeach()
set_tests_properties(package_install_has_config_targets_headers_libraries_programs
                     package_consumer_mean_D2_equals_creepkit_analyze
                     package_analysis_component_needs_no_hdf5_boost_json
                     PROPERTIES LABELS install TIMEOUT 1200 ENVIRONMENT "HDF5_USE_FILE_LOCKING=FALSE")
# The Python module from the same prefix: imported from the installed site directory, not the build tree.
if(TARGET creepkit_python)
  add_test(NAME package_python_module_imports_from_the_prefix
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_python_prefix.py
                   ${_prefix}/${CREEPKIT_PYTHON_INSTALL_DIR} ${PROJECT_SOURCE_DIR}/tests/data/foreign/lammps_tri_wrapped.dump)
  set_tests_properties(package_python_module_imports_from_the_prefix PROPERTIES LABELS install TIMEOUT 600
                       FIXTURES_REQUIRED creepkit_installed ENVIRONMENT "HDF5_USE_FILE_LOCKING=FALSE")
endif()
