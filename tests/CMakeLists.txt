# One GoogleTest executable per directory. Label "fast": run by the sanitizer build too.
# A directory whose name ends in _slow is labelled "slow" (Release build only).
function(creepkit_test_exe name dir label)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT _src)
    return()
  endif()
  add_executable(${name} ${_src})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main GTest::gmock creepkit_warnings)
  target_compile_definitions(${name} PRIVATE
    CREEPKIT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    CREEPKIT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label}
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

creepkit_test_exe(test_core core fast creepkit::core)
creepkit_test_exe(test_core_slow core_slow slow creepkit::core)
creepkit_test_exe(test_io io fast creepkit::io HDF5::HDF5)
creepkit_test_exe(test_analysis analysis fast creepkit::analysis)
creepkit_test_exe(test_analysis_slow analysis_slow slow creepkit::analysis)

if(CREEPKIT_BUILD_APPS)
  creepkit_test_exe(test_apps apps fast creepkit_app_common)
endif()
