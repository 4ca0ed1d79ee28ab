# cmake --install BUILD --prefix P: the headers, the libraries, the apps and the CMake package
# P/<libdir>/cmake/creepkit/ (creepkitConfig.cmake, its version file, one targets file per component), so
# that another project's find_package(creepkit COMPONENTS …) gets creepkit::types, creepkit::core,
# creepkit::analysis and creepkit::io with their usage requirements (docs/cmake-package.md).
# The apps' install rule is next to their targets (apps/CMakeLists.txt).
include(CMakePackageConfigHelpers)
set(CREEPKIT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/creepkit)

# One export set, and so one targets file, per component: a consumer of the analysis loads only the
# targets (and finds only the dependencies) of types and analysis.
set(CREEPKIT_INSTALLED_COMPONENTS types core analysis)
if(CREEPKIT_BUILD_IO)
  list(APPEND CREEPKIT_INSTALLED_COMPONENTS io)
endif()
foreach(_component IN LISTS CREEPKIT_INSTALLED_COMPONENTS)
  install(TARGETS creepkit_${_component} EXPORT creepkit-${_component}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT creepkit-${_component} NAMESPACE creepkit:: DESTINATION ${CREEPKIT_INSTALL_CMAKEDIR}
          FILE creepkit-${_component}-targets.cmake)
endforeach()

# The headers: one include/ tree, creepkit/core/ holding the value types' and the dynamics' headers.
set(_headers FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/libcore/types/include/creepkit
                  ${PROJECT_SOURCE_DIR}/libanalysis/include/creepkit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${_headers})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/libcore/include/creepkit/core DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/creepkit
        ${_headers})
if(CREEPKIT_BUILD_IO)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/libcore/include/creepkit/io DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/creepkit
          ${_headers})
endif()
install(FILES ${PROJECT_BINARY_DIR}/generated/creepkit/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/creepkit)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/creepkitConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/generated/creepkitConfig.cmake
                              INSTALL_DESTINATION ${CREEPKIT_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the API, so only the same major.minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/generated/creepkitConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/generated/creepkitConfig.cmake
              ${PROJECT_BINARY_DIR}/generated/creepkitConfigVersion.cmake
        DESTINATION ${CREEPKIT_INSTALL_CMAKEDIR})
