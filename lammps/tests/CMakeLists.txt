# Tests of pair_style creepkit/overlap against the built-in engine (docs/lammps.md, "Tests"): a jammed
# N = 64 packing (P = 1e-3, symmetric-gauge cell, so LAMMPS' box is a rotated, tilted copy of it) exported
# to a LAMMPS data file, run 0 under creepkit-lmp serially and on 2 MPI ranks, with newton_pair on and off,
# each result compared contact by contact, grain by grain and in total with evaluate_configuration; the
# same positions as cubes for the general kernel.
# Label "lammps" (Release build; the sanitizer build does not build LAMMPS code).
add_executable(creepkit_lammps_compare compare_with_engine.cpp)
target_link_libraries(creepkit_lammps_compare PRIVATE creepkit::io creepkit_warnings)

set(_packing ${PROJECT_SOURCE_DIR}/tests/data/packings/oct_n64_p1e-3_s3.h5)
set(_work ${CMAKE_CURRENT_BINARY_DIR})
set(_data ${_work}/oct_n64_p1e-3_s3.data)
# Relative agreement asked of every check (compare_with_engine.cpp says relative to what).
set(CREEPKIT_LAMMPS_TOLERANCE 1e-12)
# Open MPI's mpiexec: root needs --allow-run-as-root; --oversubscribe lets 2 ranks start on a machine
# that reports fewer free slots.
set(CREEPKIT_MPIEXEC_FLAGS --allow-run-as-root --oversubscribe CACHE STRING "flags of mpiexec in the LAMMPS tests")

add_test(NAME LammpsExport.PackingBecomesADataFileInTheTriangularGauge
         COMMAND creepkit-export ${_packing} --format lammps-data -o ${_data})
set_tests_properties(LammpsExport.PackingBecomesADataFileInTheTriangularGauge PROPERTIES
                     FIXTURES_SETUP lammps_data LABELS lammps)

foreach(_np 1 2)
  foreach(_newton on off)
    set(_case np${_np}_newton_${_newton})
    set(_out ${_work}/${_case})
    set(_lmp $<TARGET_FILE:creepkit-lmp> -in ${CMAKE_CURRENT_SOURCE_DIR}/contact_forces.in -log none
             -var data ${_data} -var out ${_out} -var newton ${_newton})
    if(_np EQUAL 1)
      set(_command ${_lmp})
    else()
      set(_command ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${_np} ${CREEPKIT_MPIEXEC_FLAGS} ${_lmp})
    endif()
    add_test(NAME LammpsPairStyle.RunsOnThePacking_${_case}
             COMMAND ${CMAKE_COMMAND} -DOUT=${_out} -DNPROCS=${_np} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_lmp.cmake
                     -- ${_command})
    set_tests_properties(LammpsPairStyle.RunsOnThePacking_${_case} PROPERTIES
                         FIXTURES_REQUIRED lammps_data FIXTURES_SETUP lammps_${_case} LABELS lammps
                         PROCESSORS ${_np} ENVIRONMENT "OMP_NUM_THREADS=1")
    add_test(NAME LammpsPairStyle.ForcesTorquesEnergyAndStressEqualTheBuiltinEngine_${_case}
             COMMAND creepkit_lammps_compare ${_packing} ${_out}.grains.dump ${_out}.pairs.dump
                     ${_out}.values.txt ${CREEPKIT_LAMMPS_TOLERANCE})
    set_tests_properties(LammpsPairStyle.ForcesTorquesEnergyAndStressEqualTheBuiltinEngine_${_case} PROPERTIES
                         FIXTURES_REQUIRED lammps_${_case} LABELS lammps ENVIRONMENT "OMP_NUM_THREADS=1")
  endforeach()
endforeach()

# The general kernel (evaluate_pair of two cubes) behind the same pair style: the packing's positions and
# orientations taken as cubes of in-sphere diameter 1 (V_p = 1), another configuration of overlapping
# grains (325 contacts), on 2 ranks with newton_pair off. Its weakest contact (V = 1.9e-8 d_p³) agrees to
# 1.5e-12 relative, the round-off of LAMMPS' own positions over a shallow contact (docs/lammps.md), so
# this case asks 1e-11; its per-grain and total checks stay below 1e-14.
set(_out ${_work}/cubes_np2_newton_off)
add_test(NAME LammpsPairStyle.RunsOnCubes_np2_newton_off
         COMMAND ${CMAKE_COMMAND} -DOUT=${_out} -DNPROCS=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_lmp.cmake
                 -- ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${CREEPKIT_MPIEXEC_FLAGS} $<TARGET_FILE:creepkit-lmp>
                 -in ${CMAKE_CURRENT_SOURCE_DIR}/contact_forces.in -log none -var data ${_data} -var out ${_out}
                 -var newton off -var shape cube -var volume 1)
set_tests_properties(LammpsPairStyle.RunsOnCubes_np2_newton_off PROPERTIES
                     FIXTURES_REQUIRED lammps_data FIXTURES_SETUP lammps_cubes LABELS lammps PROCESSORS 2
                     ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME LammpsPairStyle.CubeForcesTorquesEnergyAndStressEqualTheBuiltinEngine_np2_newton_off
         COMMAND creepkit_lammps_compare ${_packing} ${_out}.grains.dump ${_out}.pairs.dump ${_out}.values.txt
                 1e-11 cube)
set_tests_properties(LammpsPairStyle.CubeForcesTorquesEnergyAndStressEqualTheBuiltinEngine_np2_newton_off
                     PROPERTIES FIXTURES_REQUIRED lammps_cubes LABELS lammps ENVIRONMENT "OMP_NUM_THREADS=1")

# What the pair style refuses, with the message it gives (LAMMPS exits with status 1 after an ERROR line;
# "ERROR on proc K" for a condition of one rank's atoms).
set(_refusal_no_torque "needs per-atom torques: atom_style sphere")
set(_refusal_no_quaternions "needs the per-atom array d2_quat of 4 columns")
set(_refusal_unset_quaternions "atom 1: d2_quat .* is not a unit quaternion")
foreach(_name IN ITEMS no_torque no_quaternions unset_quaternions)
  add_test(NAME LammpsPairStyle.Refuses_${_name}
           COMMAND creepkit-lmp -in ${CMAKE_CURRENT_SOURCE_DIR}/refuses_${_name}.in -log none)
  set_tests_properties(LammpsPairStyle.Refuses_${_name} PROPERTIES LABELS lammps
                       PASS_REGULAR_EXPRESSION "ERROR( on proc [0-9]+)?: pair_style creepkit/overlap: ${_refusal_${_name}}")
endforeach()

# creepkit-creep --backend lammps against the built-in engine (docs/lammps.md, "The backend"): the jammed
# N = 512 packing of tests/data/packings (creepkit-jam --n 512 --pressure 1e-4 --seed 5) under
# σ_ext = 0.1 P, D_c = 0.05, for 50 Heun steps, 10 RKC2 steps (rkc2:8) and 50 Heun steps of Mode A, by the built-in engine and by
# LAMMPS on 1 and 2 MPI ranks (--ranks 2 relaunches creepkit-creep under mpiexec); every frame of each
# LAMMPS trajectory equals the built-in one to 1e-9 relative (compare_trajectories.cpp says relative to
# what). One 2-rank Heun run stops at step 25 and resumes from its checkpoint.
add_executable(creepkit_lammps_compare_trajectories compare_trajectories.cpp)
target_link_libraries(creepkit_lammps_compare_trajectories PRIVATE creepkit::io creepkit_warnings)
set(_backend_packing ${PROJECT_SOURCE_DIR}/tests/data/packings/oct_n512_p1e-4_s5.h5)
set(_heun_args --sigma-ext 1e-5 --D-c 0.05 --dt 0.2 --duration 10 --frames-every 2 --frames-per-decade 0
               --observables-every 1)
set(_rkc_args --sigma-ext 1e-5 --D-c 0.05 --integrator rkc2:8 --dt 4 --duration 40 --frames-every 8
              --frames-per-decade 0 --observables-every 4)
# Mode A (drag on the lattice velocity) at its default Δt, 0.004 t_0: 50 Heun steps.
set(_modeA_args --sigma-ext 1e-5 --D-c 0.05 --mode A --duration 0.2 --frames-every 0.04 --frames-per-decade 0)
set(CREEPKIT_BACKEND_TOLERANCE 1e-9)
foreach(_scheme heun rkc modeA)
  set(_ref ${_work}/backend_${_scheme}_builtin.h5)
  add_test(NAME LammpsBackend.BuiltinReference_${_scheme}
           COMMAND ${CMAKE_COMMAND} -DOUT=${_ref} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_creep.cmake --
                   $<TARGET_FILE:creepkit-creep> ${_backend_packing} -o ${_ref} ${_${_scheme}_args} -q)
  set_tests_properties(LammpsBackend.BuiltinReference_${_scheme} PROPERTIES FIXTURES_SETUP backend_${_scheme}_ref
                       LABELS lammps ENVIRONMENT "OMP_NUM_THREADS=1")
  foreach(_np 1 2)
    set(_out ${_work}/backend_${_scheme}_np${_np}.h5)
    add_test(NAME LammpsBackend.Runs_${_scheme}_np${_np}
             COMMAND ${CMAKE_COMMAND} -DOUT=${_out} "-DEXPECT=LAMMPS backend on ${_np} MPI rank" -P
                     ${CMAKE_CURRENT_SOURCE_DIR}/run_creep.cmake -- $<TARGET_FILE:creepkit-creep> ${_backend_packing}
                     -o ${_out} ${_${_scheme}_args} --backend lammps --ranks ${_np})
    set_tests_properties(LammpsBackend.Runs_${_scheme}_np${_np} PROPERTIES FIXTURES_SETUP backend_${_scheme}_np${_np}
                         LABELS lammps PROCESSORS ${_np} ENVIRONMENT "OMP_NUM_THREADS=1")
    add_test(NAME LammpsBackend.EqualsTheBuiltinEngine_${_scheme}_np${_np}
             COMMAND creepkit_lammps_compare_trajectories ${_ref} ${_out} ${CREEPKIT_BACKEND_TOLERANCE})
    set_tests_properties(LammpsBackend.EqualsTheBuiltinEngine_${_scheme}_np${_np} PROPERTIES
                         FIXTURES_REQUIRED "backend_${_scheme}_ref;backend_${_scheme}_np${_np}" LABELS lammps)
  endforeach()
endforeach()

set(_out ${_work}/backend_heun_np2_resumed.h5)
add_test(NAME LammpsBackend.StopsAtStep25_heun_np2
         COMMAND ${CMAKE_COMMAND} -DOUT=${_out} -DEXIT=3 "-DEXPECT=stopped at step 25" -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/run_creep.cmake --
                 $<TARGET_FILE:creepkit-creep> ${_backend_packing} -o ${_out} ${_heun_args} --backend lammps --ranks 2
                 --stop-at-step 25)
set_tests_properties(LammpsBackend.StopsAtStep25_heun_np2 PROPERTIES FIXTURES_SETUP backend_stopped LABELS lammps
                     PROCESSORS 2 ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME LammpsBackend.Resumes_heun_np2
         COMMAND ${CMAKE_COMMAND} -DOUT=${_out} -DRESUME=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_creep.cmake --
                 $<TARGET_FILE:creepkit-creep> ${_backend_packing} -o ${_out} ${_heun_args} --backend lammps --ranks 2
                 --resume)
set_tests_properties(LammpsBackend.Resumes_heun_np2 PROPERTIES FIXTURES_REQUIRED backend_stopped
                     FIXTURES_SETUP backend_resumed LABELS lammps PROCESSORS 2 ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME LammpsBackend.ResumedRunEqualsTheBuiltinEngine_heun_np2
         COMMAND creepkit_lammps_compare_trajectories ${_work}/backend_heun_builtin.h5 ${_out} ${CREEPKIT_BACKEND_TOLERANCE})
set_tests_properties(LammpsBackend.ResumedRunEqualsTheBuiltinEngine_heun_np2 PROPERTIES
                     FIXTURES_REQUIRED "backend_heun_ref;backend_resumed" LABELS lammps)

# What --backend and --ranks refuse.
add_test(NAME LammpsBackend.RefusesAnUnknownBackend COMMAND creepkit-creep ${_backend_packing} -o ${_work}/never.h5
                                                            --sigma-ext 1e-5 --duration 1 --backend gromacs)
set_tests_properties(LammpsBackend.RefusesAnUnknownBackend PROPERTIES LABELS lammps
                     PASS_REGULAR_EXPRESSION "--backend 'gromacs': builtin or lammps")
add_test(NAME LammpsBackend.RefusesRanksWithoutLammps COMMAND creepkit-creep ${_backend_packing} -o ${_work}/never.h5
                                                              --sigma-ext 1e-5 --duration 1 --ranks 2)
set_tests_properties(LammpsBackend.RefusesRanksWithoutLammps PROPERTIES LABELS lammps
                     PASS_REGULAR_EXPRESSION "--ranks needs --backend lammps")

# examples/lammps/in.creep runs under creepkit-lmp, and a run stopped by write_restart and continued by
# in.creep.continue (read on another rank count) ends where the uninterrupted run ends (restart_continues.cmake).
add_test(NAME LammpsExamples.CreepDeckContinuesFromItsRestartFile
         COMMAND ${CMAKE_COMMAND} -DLMP=$<TARGET_FILE:creepkit-lmp>
                 "-DMPIEXEC=${MPIEXEC_EXECUTABLE};${MPIEXEC_NUMPROC_FLAG};2;${CREEPKIT_MPIEXEC_FLAGS}"
                 -DEXAMPLES=${PROJECT_SOURCE_DIR}/examples/lammps -DDATA=${_data} -DWORK=${_work} -DSTEPS=50
                 "-DVARS=-var;pressure;1e-3;-var;sigma;4e-6;-var;integrator;rkc2:4;-var;dt;0.2;-var;every;10"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/restart_continues.cmake)
set_tests_properties(LammpsExamples.CreepDeckContinuesFromItsRestartFile PROPERTIES FIXTURES_REQUIRED lammps_data
                     LABELS lammps PROCESSORS 2 ENVIRONMENT "OMP_NUM_THREADS=1")

# creepkit-study with `backend = lammps` and `ranks = 2`: a small group runs to its fit, every creep run
# through the LAMMPS backend on 2 MPI ranks (relaunched under mpiexec from the study's process pool).
set(_study_ini ${_work}/study_lammps.ini)
file(WRITE ${_study_ini} "[g]\npressure = 1e-3\npackings = ${PROJECT_SOURCE_DIR}/tests/data/packings/oct_n64_p1e-3_s3.h5\n"
                         "sigma_ext = 4e-5\ntau1 = 100\nduration = 2.2\nbackend = lammps\nranks = 2\n")
add_test(NAME LammpsStudy.GroupWithTheLammpsBackendRunsToItsFit
         COMMAND ${CMAKE_COMMAND} -DOUT=${_work}/study_lammps_out "-DEXPECT=done   g fit" -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/run_creep.cmake -- $<TARGET_FILE:creepkit-study> ${_study_ini}
                 -o ${_work}/study_lammps_out --bin-dir ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(LammpsStudy.GroupWithTheLammpsBackendRunsToItsFit PROPERTIES LABELS lammps PROCESSORS 2
                     ENVIRONMENT "OMP_NUM_THREADS=1")

# A LAMMPS error inside --backend lammps reaches stderr (LAMMPS' screen is off; its log is TRAJ.lammps.log):
# a time step far past the stability bound makes the first cell update fail.
set(_out ${_work}/backend_unstable.h5)
add_test(NAME LammpsBackend.LammpsErrorsReachStderr
         COMMAND ${CMAKE_COMMAND} -DOUT=${_out} -DEXIT=1
                 "-DEXPECT=LAMMPS stopped: ERROR: fix creepkit/overdamped: creep step 1 [^\n]*cell update failed" -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/run_creep.cmake -- $<TARGET_FILE:creepkit-creep> ${_packing} -o ${_out}
                 --sigma-ext 4e-6 --duration 1e6 --dt 1e5 --integrator rkc2:2 --backend lammps)
set_tests_properties(LammpsBackend.LammpsErrorsReachStderr PROPERTIES LABELS lammps ENVIRONMENT "OMP_NUM_THREADS=1")

# What fix creepkit/overdamped refuses, each with its message (fix_refusals.in).
set(_fix_refusals
    "no_pressure|all|sigma_ext 1e-5|needs 'pressure P'"
    "unknown_keyword|all|pressure 1e-3 gamma 2|unknown keyword 'gamma'"
    "group_not_all|half|pressure 1e-3|acts on group all only"
    "negative_dt|all|pressure 1e-3 dt -1|dt = -1 must be finite and > 0"
    "unknown_integrator|all|pressure 1e-3 integrator rk4|unknown integrator"
    "one_stage|all|pressure 1e-3 integrator rkc2:1|stages = 1 must be in \\[2, 200\\]"
    "fixed_cell_with_load|all|pressure 1e-3 fixed_cell yes sigma_ext 1e-5|must be 0 with a fixed cell"
    "zero_dc|all|pressure 1e-3 D_c 0|D_c = 0 must be finite and > 0"
    "unknown_mode|all|pressure 1e-3 mode C|dissipation mode 'C'")
foreach(_case IN LISTS _fix_refusals)
  string(REPLACE "|" ";" _f "${_case}")
  list(GET _f 0 _name)
  list(GET _f 1 _group)
  list(GET _f 2 _args)
  list(GET _f 3 _message)
  add_test(NAME LammpsFix.Refuses_${_name}
           COMMAND creepkit-lmp -in ${CMAKE_CURRENT_SOURCE_DIR}/fix_refusals.in -log none -var data ${_data}
                   -var group ${_group} -var args ${_args})
  set_tests_properties(LammpsFix.Refuses_${_name} PROPERTIES FIXTURES_REQUIRED lammps_data LABELS lammps
                       PASS_REGULAR_EXPRESSION "ERROR: fix creepkit/overdamped: [^\n]*${_message}")
endforeach()
add_test(NAME LammpsFix.Refuses_orthogonal_box
         COMMAND creepkit-lmp -in ${CMAKE_CURRENT_SOURCE_DIR}/fix_refusals.in -log none -var data ${_data}
                 -var group all -var args "pressure 1e-3" -var orthogonal yes)
set_tests_properties(LammpsFix.Refuses_orthogonal_box PROPERTIES FIXTURES_REQUIRED lammps_data LABELS lammps
                     PASS_REGULAR_EXPRESSION "ERROR: fix creepkit/overdamped: needs a triclinic box")

# From LAMMPS back to creepkit (docs/lammps.md, "From LAMMPS to creepkit"): the exported packing read by
# creepkit-lmp and written again by LAMMPS itself, with write_data and write_dump, directly and through a
# restart file (write_restart, read_restart, the fix again), each imported by creepkit-import. The
# packings must equal the original to 1e-14 (cell and positions relative, quaternions up to sign),
# except the orientations of the data files: LAMMPS 2022-01's write_data prints the d2_quat values of a
# fix property/atom with %g, 6 significant digits (each component to 5e-7, so a quaternion to 1e-6 and,
# normalised, to 2e-6), so those are asked to 2e-6.
add_executable(creepkit_lammps_compare_import compare_imported.cpp)
target_link_libraries(creepkit_lammps_compare_import PRIVATE creepkit::io creepkit_warnings)
target_include_directories(creepkit_lammps_compare_import PRIVATE ${PROJECT_SOURCE_DIR}/tests)
set(_out ${_work}/write_data)
add_test(NAME LammpsImport.LammpsWritesThePackingDirectlyAndThroughARestart
         COMMAND ${CMAKE_COMMAND} -E env OMP_NUM_THREADS=1 $<TARGET_FILE:creepkit-lmp>
                 -in ${CMAKE_CURRENT_SOURCE_DIR}/write_data.in -log none -var data ${_data} -var out ${_out})
set_tests_properties(LammpsImport.LammpsWritesThePackingDirectlyAndThroughARestart PROPERTIES
                     FIXTURES_REQUIRED lammps_data FIXTURES_SETUP lammps_write_data LABELS lammps)
foreach(_route IN ITEMS data dump restart.data restart.dump)
  string(REPLACE "." "_" _name ${_route})
  add_test(NAME LammpsImport.ImportsTheFileLammpsWrote_${_name}
           COMMAND creepkit-import ${_out}.${_route} -o ${_out}.${_route}.h5 --quiet)
  set_tests_properties(LammpsImport.ImportsTheFileLammpsWrote_${_name} PROPERTIES
                       FIXTURES_REQUIRED lammps_write_data FIXTURES_SETUP lammps_import_${_name} LABELS lammps)
  set(_q_tolerance 1e-14)
  if(_route MATCHES "data$")
    set(_q_tolerance 2e-6)
  endif()
  add_test(NAME LammpsImport.ImportedPackingEqualsTheOriginal_${_name}
           COMMAND creepkit_lammps_compare_import ${_packing} ${_out}.${_route}.h5 1e-14 ${_q_tolerance})
  set_tests_properties(LammpsImport.ImportedPackingEqualsTheOriginal_${_name} PROPERTIES
                       FIXTURES_REQUIRED lammps_import_${_name} LABELS lammps)
endforeach()

# A run may switch engines at a resume: the built-in engine stops at step 25, LAMMPS on 2 ranks resumes
# from its checkpoint, and the trajectory equals the built-in engine's uninterrupted one to 1e-9.
set(_out ${_work}/backend_switch.h5)
add_test(NAME LammpsBackend.BuiltinStopsAtStep25_switch
         COMMAND ${CMAKE_COMMAND} -DOUT=${_out} -DEXIT=3 "-DEXPECT=stopped at step 25" -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/run_creep.cmake -- $<TARGET_FILE:creepkit-creep> ${_backend_packing}
                 -o ${_out} ${_heun_args} --stop-at-step 25)
set_tests_properties(LammpsBackend.BuiltinStopsAtStep25_switch PROPERTIES FIXTURES_SETUP backend_switch_stopped
                     LABELS lammps ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME LammpsBackend.LammpsResumesTheBuiltinCheckpoint_switch
         COMMAND ${CMAKE_COMMAND} -DOUT=${_out} -DRESUME=1 "-DEXPECT=LAMMPS backend on 2 MPI ranks" -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/run_creep.cmake -- $<TARGET_FILE:creepkit-creep> ${_backend_packing}
                 -o ${_out} ${_heun_args} --backend lammps --ranks 2 --resume)
set_tests_properties(LammpsBackend.LammpsResumesTheBuiltinCheckpoint_switch PROPERTIES
                     FIXTURES_REQUIRED backend_switch_stopped FIXTURES_SETUP backend_switch_resumed LABELS lammps
                     PROCESSORS 2 ENVIRONMENT "OMP_NUM_THREADS=1")
add_test(NAME LammpsBackend.SwitchedRunEqualsTheBuiltinEngine
         COMMAND creepkit_lammps_compare_trajectories ${_work}/backend_heun_builtin.h5 ${_out} ${CREEPKIT_BACKEND_TOLERANCE})
set_tests_properties(LammpsBackend.SwitchedRunEqualsTheBuiltinEngine PROPERTIES
                     FIXTURES_REQUIRED "backend_heun_ref;backend_switch_resumed" LABELS lammps)
