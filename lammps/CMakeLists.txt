# The LAMMPS backend (docs/lammps.md): the pair style creepkit/overlap, registered at run time into a LAMMPS
# instance by creepkit-lmp, and its tests against the built-in engine. Needs Debian's liblammps-dev (LAMMPS
# 2022-01, CMake package LAMMPS), MPI (libopenmpi-dev) and the fmt headers its headers include
# (libfmt-dev); without any of them it is skipped with a status message and the rest of creepkit builds.
find_package(LAMMPS QUIET CONFIG)
find_package(MPI QUIET COMPONENTS CXX)
find_path(CREEPKIT_FMT_INCLUDE_DIR fmt/format.h)
set(_missing "")
if(NOT LAMMPS_FOUND)
  list(APPEND _missing "LAMMPS (liblammps-dev)")
endif()
if(NOT MPI_CXX_FOUND)
  list(APPEND _missing "MPI (libopenmpi-dev)")
endif()
if(NOT CREEPKIT_FMT_INCLUDE_DIR)
  list(APPEND _missing "fmt headers (libfmt-dev)")
endif()
if(_missing)
  list(JOIN _missing ", " _missing)
  message(STATUS "CREEPKIT_BUILD_LAMMPS: off, not found: ${_missing}; creepkit-lmp, the pair style "
                 "creepkit/overlap and their tests are not built (sh scripts/install-deps.sh installs them)")
  return()
endif()
message(STATUS "CREEPKIT_BUILD_LAMMPS: on (LAMMPS ${LAMMPS_VERSION}, MPI ${MPI_CXX_VERSION})")

# The styles: libcore's contact kernel behind LAMMPS' Pair interface, and its overdamped dynamics as a Fix.
add_library(creepkit_lammps STATIC src/pair_creepkit_overlap.cpp src/fix_creepkit_overdamped.cpp
            src/fix_creepkit_overdamped_atoms.cpp src/stage_scheme.cpp src/register_styles.cpp
            src/lammps_backend.cpp src/mpi_launch.cpp)
add_library(creepkit::lammps ALIAS creepkit_lammps)
target_include_directories(creepkit_lammps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(creepkit_lammps SYSTEM PUBLIC ${CREEPKIT_FMT_INCLUDE_DIR})
# OMPI_SKIP_MPICXX: no Open MPI C++ bindings (lammps_headers.hpp).
target_compile_definitions(creepkit_lammps PUBLIC OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
target_link_libraries(creepkit_lammps PUBLIC creepkit::core LAMMPS::lammps MPI::MPI_CXX PRIVATE creepkit_warnings)
target_compile_definitions(creepkit_lammps PRIVATE "CREEPKIT_MPIEXEC=\"${MPIEXEC_EXECUTABLE}\"")

# creepkit-creep --backend lammps: the backend behind SimulationBackend (lammps_backend.hpp). The program's
# own sources test CREEPKIT_HAVE_LAMMPS (apps/CMakeLists.txt builds it without the shared precompiled
# header, whose flags would differ).
if(TARGET creepkit-creep)
  target_link_libraries(creepkit-creep PRIVATE creepkit_lammps)
  target_compile_definitions(creepkit-creep PRIVATE CREEPKIT_HAVE_LAMMPS)
endif()

add_executable(creepkit-lmp app/main.cpp)
target_link_libraries(creepkit-lmp PRIVATE creepkit_lammps creepkit_warnings)
set_target_properties(creepkit-lmp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(CREEPKIT_INSTALL)
  install(TARGETS creepkit-lmp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

if(CREEPKIT_BUILD_TESTS AND CREEPKIT_BUILD_APPS)  # the tests run creepkit-export
  add_subdirectory(tests)
endif()
