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
