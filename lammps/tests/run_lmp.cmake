# One creepkit-lmp run of a pair-style test: removes the outputs of an earlier run, runs the command given
# after "--", fails on a non-zero exit status, and checks that LAMMPS ran on NPROCS ranks (its "MPI processor
# grid" line), so that a 2-rank test cannot pass as a serial one.
#   cmake -DOUT=PREFIX -DNPROCS=N -P run_lmp.cmake -- COMMAND ARGS...
include(${CMAKE_CURRENT_LIST_DIR}/command_after_dashes.cmake)
if(NOT COMMAND)
  message(FATAL_ERROR "usage: cmake -DOUT=PREFIX -DNPROCS=N -P run_lmp.cmake -- COMMAND ARGS...")
endif()
file(REMOVE ${OUT}.grains.dump ${OUT}.pairs.dump ${OUT}.values.txt ${OUT}.log)
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
file(WRITE ${OUT}.log "${_out}${_err}")
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "creepkit-lmp failed (${_rc}):\n${_out}\n${_err}")
endif()
string(REGEX MATCH "([0-9]+) by ([0-9]+) by ([0-9]+) MPI processor grid" _grid "${_out}")
if(NOT _grid)
  message(FATAL_ERROR "no 'MPI processor grid' line in the output:\n${_out}")
endif()
math(EXPR _n "${CMAKE_MATCH_1} * ${CMAKE_MATCH_2} * ${CMAKE_MATCH_3}")
if(NOT _n EQUAL NPROCS)
  message(FATAL_ERROR "LAMMPS ran on ${_n} ranks, not ${NPROCS}: ${_grid}")
endif()
message(STATUS "${_grid}")
