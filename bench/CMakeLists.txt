# Google Benchmark programs: never run by ctest. Each bench/*.cpp is one program bench-<name>.
file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_f IN LISTS _src)
  get_filename_component(_name ${_f} NAME_WE)
  add_executable(bench-${_name} ${_f})
  target_link_libraries(bench-${_name} PRIVATE creepkit::io creepkit::analysis benchmark::benchmark
                        creepkit_warnings)
  if(TARGET creepkit_app_common)
    target_link_libraries(bench-${_name} PRIVATE creepkit_app_common)   # bench_analyze times the app's job
  endif()
  set_target_properties(bench-${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()
