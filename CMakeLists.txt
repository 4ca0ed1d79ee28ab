cmake_minimum_required(VERSION 3.25)
project(creepkit VERSION 0.1.0 LANGUAGES C CXX)   # C is required: FindHDF5's C component try_compiles C

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Built on its own, creepkit defaults to Release; as a subproject (add_subdirectory) it leaves the parent's
# build type, warnings and tests alone (docs/cmake-package.md).
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(CMakeDependentOption)
option(CREEPKIT_BUILD_IO "Build creepkit::io, the trajectory and table I/O (needs HDF5)" ON)
cmake_dependent_option(CREEPKIT_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL}
                       CREEPKIT_BUILD_IO OFF)
cmake_dependent_option(CREEPKIT_BUILD_APPS "Build the command-line apps" ${PROJECT_IS_TOP_LEVEL}
                       CREEPKIT_BUILD_IO OFF)
cmake_dependent_option(CREEPKIT_BUILD_BENCHMARKS "Build the Google Benchmark programs (never run by ctest)"
                       ${PROJECT_IS_TOP_LEVEL} CREEPKIT_BUILD_IO OFF)
# A parent project that adds creepkit with add_subdirectory does not install it unless it asks to.
option(CREEPKIT_INSTALL "Install creepkit's headers, libraries, apps and CMake package (cmake/Install.cmake)"
       ${PROJECT_IS_TOP_LEVEL})
option(CREEPKIT_WARNINGS_AS_ERRORS "Compile creepkit's own sources with -Werror" ${PROJECT_IS_TOP_LEVEL})
option(CREEPKIT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
cmake_dependent_option(CREEPKIT_BUILD_PYTHON "Build the Python module creepkit (pybind11; skipped with a message if missing)"
                       ${PROJECT_IS_TOP_LEVEL} CREEPKIT_BUILD_IO OFF)
cmake_dependent_option(CREEPKIT_BUILD_LAMMPS
                       "Build creepkit-lmp and the LAMMPS pair style (skipped, with a message, without LAMMPS, MPI or fmt)"
                       ${PROJECT_IS_TOP_LEVEL} CREEPKIT_BUILD_IO OFF)
option(CREEPKIT_FUZZ "Build the libFuzzer targets of tests/fuzz (Clang; everything instrumented with ASan + UBSan)" OFF)

if(CREEPKIT_FUZZ AND NOT CREEPKIT_BUILD_IO)
  message(FATAL_ERROR "CREEPKIT_FUZZ fuzzes the readers of creepkit::io: leave CREEPKIT_BUILD_IO on")
endif()

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)
include(cmake/Version.cmake)

add_subdirectory(libcore)
add_subdirectory(libanalysis)
if(CREEPKIT_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(CREEPKIT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
# The sanitizer options of tests that read untrusted files: libhdf5 allocates sizes it reads from a file
# before it checks them; glibc refuses an impossible size and HDF5 reports an error, so ASan must return
# null too rather than abort (docs/fuzzing.md).
set(CREEPKIT_ASAN_UNTRUSTED "ASAN_OPTIONS=allocator_may_return_null=1:detect_leaks=1:abort_on_error=0")
if(CREEPKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CREEPKIT_BUILD_TESTS OR CREEPKIT_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
if(CREEPKIT_BUILD_LAMMPS)
  add_subdirectory(lammps)
endif()
if(CREEPKIT_BUILD_BENCHMARKS AND benchmark_FOUND)
  add_subdirectory(bench)
endif()
if(CREEPKIT_INSTALL)
  include(cmake/Install.cmake)
endif()
