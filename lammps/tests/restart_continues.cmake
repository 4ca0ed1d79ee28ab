# examples/lammps/in.creep and in.creep.continue under creepkit-lmp: the straight run of 2·STEPS creep
# steps on one rank; the same run stopped after STEPS steps on two ranks (write_restart); its continuation
# from the restart file on one rank, which must end in the straight run's γ and ε_v to 1e-9 relative (the
# deck checks, and exits with status 1 otherwise).
#   cmake -DLMP=creepkit-lmp -DMPIEXEC="mpiexec;-n;2;flags" -DEXAMPLES=DIR -DDATA=F.data -DWORK=DIR
#         -DSTEPS=N -DVARS="-var;pressure;P;..." -P restart_continues.cmake
function(run_deck name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err WORKING_DIRECTORY ${WORK})
  file(WRITE ${WORK}/${name}.out "${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${name}: exit status ${rc}\n${out}\n${err}")
  endif()
  string(REGEX MATCH "creep: t = [^\n]*" line "${out}")
  if(NOT line)
    message(FATAL_ERROR "${name}: no 'creep:' line\n${out}")
  endif()
  message(STATUS "${name}: ${line}")
  set(last_line "${line}" PARENT_SCOPE)
  set(last_out "${out}" PARENT_SCOPE)
endfunction()

math(EXPR _twice "2 * ${STEPS}")
run_deck(straight ${LMP} -in ${EXAMPLES}/in.creep -log none -var data ${DATA} ${VARS} -var steps ${_twice}
         -var out straight)
string(REGEX MATCH "eps_v ([^ ]+) gamma ([^ \n]+)" _m "${last_line}")
set(_eps_v ${CMAKE_MATCH_1})
set(_gamma ${CMAKE_MATCH_2})
run_deck(half ${MPIEXEC} ${LMP} -in ${EXAMPLES}/in.creep -log none -var data ${DATA} ${VARS} -var steps ${STEPS}
         -var out half)
if(NOT last_out MATCHES "1 by 1 by 2 MPI processor grid|1 by 2 by 1 MPI processor grid|2 by 1 by 1 MPI processor grid")
  message(FATAL_ERROR "the stopped run did not run on 2 ranks")
endif()
run_deck(continued ${LMP} -in ${EXAMPLES}/in.creep.continue -log none -var restart half.restart ${VARS}
         -var steps ${STEPS} -var ref_gamma ${_gamma} -var ref_eps_v ${_eps_v})
if(NOT last_out MATCHES "relative to the reference")
  message(FATAL_ERROR "the continued run did not compare with the reference")
endif()
