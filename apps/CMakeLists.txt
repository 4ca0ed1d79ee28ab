# Every directory apps/<name>/ (except common/) is one program, creepkit-<name>, built from its *.cpp.
# apps/common/ holds what the programs share (option parsing conventions, --version, error exit).
file(GLOB _common CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
add_library(creepkit_app_common STATIC ${_common})
target_include_directories(creepkit_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(creepkit_app_common PUBLIC creepkit::io creepkit::analysis Boost::program_options
                      creepkit_version PRIVATE creepkit_warnings)
# The heavy headers every program includes (option parsing, JSON, Eigen), precompiled once here and reused
# by each program (REUSE_FROM below: the programs link this library, so their flags are its flags).
target_precompile_headers(creepkit_app_common PRIVATE <boost/program_options.hpp> <nlohmann/json.hpp>
                          <Eigen/Dense> <iostream> <string> <vector>)

file(GLOB _dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_d IN LISTS _dirs)
  get_filename_component(_name ${_d} NAME)
  if(IS_DIRECTORY ${_d} AND NOT _name STREQUAL "common")
    file(GLOB _src CONFIGURE_DEPENDS ${_d}/*.cpp)
    if(_src)
      add_executable(creepkit-${_name} ${_src})
      target_link_libraries(creepkit-${_name} PRIVATE creepkit_app_common creepkit_warnings)
      if(NOT _name STREQUAL "creep")  # creep may link the LAMMPS backend (lammps/CMakeLists.txt): other flags
        target_precompile_headers(creepkit-${_name} REUSE_FROM creepkit_app_common)
      endif()
      set_target_properties(creepkit-${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
      if(CREEPKIT_INSTALL)
        install(TARGETS creepkit-${_name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
      endif()
    endif()
  endif()
endforeach()
