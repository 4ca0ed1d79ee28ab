# The third-party dependencies, found per part of creepkit that needs them, so that a build of the analysis
# alone (CREEPKIT_BUILD_IO=OFF) needs neither HDF5 nor Boost. Every one is a Debian 12 package
# (scripts/install-deps.sh). The installed package finds the same ones per component
# (cmake/creepkitConfig.cmake.in keeps the two lists in step).

# --- creepkit::types, creepkit::core, creepkit::analysis ---
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)                 # Eigen3::Eigen
endif()
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)     # no CMake config in Debian 12

# Random123 (core's random streams, never in a public header) is header-only without a CMake config:
# check that it is there.
find_path(RANDOM123_INCLUDE_DIR NAMES Random123/philox.h REQUIRED)
if(NOT TARGET creepkit_random123)
  add_library(creepkit_random123 INTERFACE)
  target_include_directories(creepkit_random123 SYSTEM INTERFACE ${RANDOM123_INCLUDE_DIR})
endif()

# --- creepkit::io: HDF5 inside, nlohmann_json in its public headers ---
if(CREEPKIT_BUILD_IO)
  set(HDF5_PREFER_PARALLEL OFF)
  find_package(HDF5 REQUIRED COMPONENTS C)                      # serial libhdf5-dev, C API only
  if(HDF5_IS_PARALLEL)
    message(FATAL_ERROR "parallel HDF5 picked up (${HDF5_INCLUDE_DIRS}); creepkit wants libhdf5-dev (serial). "
                        "Pass -DHDF5_C_COMPILER_EXECUTABLE=/usr/bin/h5cc")
  endif()
  find_package(nlohmann_json 3.11 REQUIRED)
endif()

# --- the apps, and the fuzz targets of the study INI and option parsers (built with the tests) ---
if(CREEPKIT_BUILD_APPS OR CREEPKIT_BUILD_TESTS OR CREEPKIT_FUZZ)
  find_package(Boost 1.74 REQUIRED CONFIG COMPONENTS program_options)
endif()

if(CREEPKIT_BUILD_TESTS)
  find_package(GTest 1.12 REQUIRED CONFIG)                   # GTest::gtest, GTest::gtest_main, GTest::gmock
  include(GoogleTest)
endif()
if(CREEPKIT_BUILD_BENCHMARKS)
  find_package(benchmark 1.7 CONFIG)                         # benchmark::benchmark
endif()
