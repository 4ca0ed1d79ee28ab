# creepkit version string: the CMake project version plus the git commit of the source tree. The header is
# written at configure time and again at every build (cmake/WriteVersion.cmake, rewritten only when the
# commit changed), so a build directory kept across commits stamps the commit it was built from.
find_package(Git QUIET)
set(CREEPKIT_VERSION_HEADER ${PROJECT_BINARY_DIR}/generated/creepkit/version.hpp)
set(_creepkit_version_args -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DGIT_EXECUTABLE=${GIT_EXECUTABLE}
    -DPROJECT_VERSION=${PROJECT_VERSION} -DINPUT=${PROJECT_SOURCE_DIR}/cmake/version.hpp.in
    -DOUTPUT=${CREEPKIT_VERSION_HEADER})
execute_process(COMMAND ${CMAKE_COMMAND} ${_creepkit_version_args} -P ${PROJECT_SOURCE_DIR}/cmake/WriteVersion.cmake
                RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "cmake/WriteVersion.cmake failed (${_rc})")
endif()
add_custom_target(creepkit_version_header
                  COMMAND ${CMAKE_COMMAND} ${_creepkit_version_args} -P ${PROJECT_SOURCE_DIR}/cmake/WriteVersion.cmake
                  BYPRODUCTS ${CREEPKIT_VERSION_HEADER} VERBATIM)
add_library(creepkit_version INTERFACE)
# An interface library's dependencies are followed by every target that links it.
add_dependencies(creepkit_version creepkit_version_header)
target_include_directories(creepkit_version INTERFACE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
