# creepkit::analysis — frames to physics (docs/model.md §6–§7). Uses core's value types, never the dynamics.
file(GLOB CREEPKIT_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(creepkit_analysis STATIC ${CREEPKIT_ANALYSIS_SOURCES})
add_library(creepkit::analysis ALIAS creepkit_analysis)
set_target_properties(creepkit_analysis PROPERTIES EXPORT_NAME analysis)
target_include_directories(creepkit_analysis PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Only the value types of libcore (creepkit::types): a header of the dynamics, the contacts or io is not on
# this target's include path, so including one fails to compile.
target_link_libraries(creepkit_analysis PUBLIC creepkit_types
                      PRIVATE $<BUILD_INTERFACE:creepkit_warnings> OpenMP::OpenMP_CXX PkgConfig::FFTW3)
