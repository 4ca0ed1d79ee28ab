# The command given after "--" on a `cmake -P SCRIPT -- COMMAND ARGS...` line, as the list COMMAND
# (run_lmp.cmake, run_creep.cmake).
set(COMMAND "")
set(_after OFF)
math(EXPR _last "${CMAKE_ARGC} - 1")
foreach(_k RANGE ${_last})
  if(_after)
    list(APPEND COMMAND "${CMAKE_ARGV${_k}}")
  elseif(CMAKE_ARGV${_k} STREQUAL "--")
    set(_after ON)
  endif()
endforeach()
