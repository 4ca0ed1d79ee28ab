# creepkit::types — the value types and their geometry (cell, frames, states, strain, orientations, shapes,
#                   pair search): all that libanalysis may use of libcore. types/ holds its headers and sources.
# creepkit::core  — the physics kernels (contacts, dynamics, packings); links types.
# creepkit::io    — trajectory and table I/O; the only code that touches HDF5 (CREEPKIT_BUILD_IO).
# Each target's sources mirror its headers' directories (src/contact/ for include/creepkit/core/contact/, …),
# one concept per file. What a target links only to build itself (warnings, Random123, the version header)
# is $<BUILD_INTERFACE:…>: the installed package (cmake/Install.cmake) does not carry it.
file(GLOB_RECURSE CREEPKIT_TYPES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/types/src/*.cpp)
add_library(creepkit_types STATIC ${CREEPKIT_TYPES_SOURCES})
add_library(creepkit::types ALIAS creepkit_types)
set_target_properties(creepkit_types PROPERTIES EXPORT_NAME types)
target_include_directories(creepkit_types PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/types/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(creepkit_types PUBLIC cxx_std_20)
target_link_libraries(creepkit_types PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE $<BUILD_INTERFACE:creepkit_warnings>)

file(GLOB CREEPKIT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/contact/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/dynamics/*.cpp)
add_library(creepkit_core STATIC ${CREEPKIT_CORE_SOURCES})
add_library(creepkit::core ALIAS creepkit_core)
set_target_properties(creepkit_core PROPERTIES EXPORT_NAME core)
target_include_directories(creepkit_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(creepkit_core PUBLIC cxx_std_20)
target_link_libraries(creepkit_core PUBLIC creepkit_types Eigen3::Eigen OpenMP::OpenMP_CXX
                      PRIVATE $<BUILD_INTERFACE:creepkit_warnings> $<BUILD_INTERFACE:creepkit_random123>)
# The two contact kernels' files compile alone in a unity build: each is a large unit of its own, the
# general kernel's file-local helpers must not meet another file's, and the octahedron kernel's files
# (all in namespace creepkit::core::octahedron) are optimised the same with unity on or off.
file(GLOB _kernel_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/contact/octahedron_*.cpp)
set_source_files_properties(${_kernel_sources} src/contact/pair_kernel.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

if(CREEPKIT_BUILD_IO)
  file(GLOB CREEPKIT_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/io/*.cpp)
  add_library(creepkit_io STATIC ${CREEPKIT_IO_SOURCES})
  add_library(creepkit::io ALIAS creepkit_io)
  set_target_properties(creepkit_io PROPERTIES EXPORT_NAME io)
  target_include_directories(creepkit_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # io links analysis for the value types of an analysis result (analysis_result_writer.hpp); analysis never
  # reaches io.
  target_link_libraries(creepkit_io PUBLIC creepkit_core creepkit_analysis nlohmann_json::nlohmann_json
                        PRIVATE $<BUILD_INTERFACE:creepkit_warnings> $<BUILD_INTERFACE:creepkit_version> HDF5::HDF5)
endif()
