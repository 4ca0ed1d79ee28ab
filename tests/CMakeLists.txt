# Compile settings every test program shares (and the precompiled-header owner below, whose flags must match).
function(creepkit_test_settings name)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})   # "support/…": shared test code
  target_compile_definitions(${name} PRIVATE
    CREEPKIT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    CREEPKIT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # Test code at -O1 in Release (the libraries keep -O3): the test files, most of the build, compile much faster.
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  if(CREEPKIT_SANITIZE)
    # Under the sanitizers the test code at -O0 (the libraries -O1): a third less compile time (docs/benchmarks.md).
    target_compile_options(${name} PRIVATE -O0)
  endif()
endfunction()

# One precompiled header for every test program: one per program cost more to generate than it saved.
set(CREEPKIT_TEST_PCH_HEADERS <gtest/gtest.h> <gmock/gmock.h> <Eigen/Dense> <vector> <string>)
add_library(creepkit_test_pch OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/support/pch_anchor.cpp)
target_link_libraries(creepkit_test_pch PRIVATE creepkit::core GTest::gtest GTest::gmock creepkit_warnings)
# Compiled with the test flags: -Winvalid-pch refuses a header built with other flags.
creepkit_test_settings(creepkit_test_pch)
target_precompile_headers(creepkit_test_pch PRIVATE ${CREEPKIT_TEST_PCH_HEADERS})

# One GoogleTest executable per directory. Label "fast": run by the sanitizer build too.
# A directory whose name ends in _slow is labelled "slow" (Release build only).
function(creepkit_test_exe name dir label)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT _src)
    return()
  endif()
  add_executable(${name} ${_src})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main GTest::gmock creepkit_warnings)
  creepkit_test_settings(${name})
  target_precompile_headers(${name} REUSE_FROM creepkit_test_pch)
  if(CREEPKIT_SANITIZE)
    # Libraries first on the link line: the linker keeps their -O1 inline copies, not the -O0 test code's.
    set(_first "")
    foreach(_lib IN ITEMS creepkit_core creepkit_io creepkit_analysis)
      string(REPLACE "creepkit_" "creepkit::" _alias ${_lib})
      if(_lib STREQUAL "creepkit_core" OR _alias IN_LIST ARGN OR "creepkit_app_common" IN_LIST ARGN)
        list(APPEND _first "$<TARGET_FILE:${_lib}>")
      endif()
    endforeach()
    target_link_options(${name} PRIVATE "LINKER:--whole-archive" ${_first} "LINKER:--no-whole-archive")
  endif()
  if(CREEPKIT_SANITIZE)
    # One process per program (a sanitized start is slow); test_core and test_io, the longest, as 3 shards
    # each, started first.
    set(_shards 1)
    if(name STREQUAL "test_core" OR name STREQUAL "test_io")
      set(_shards 3)
    endif()
    if(_shards EQUAL 1)
      add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
      set_tests_properties(${name} PROPERTIES LABELS ${label})
    else()
      math(EXPR _last "${_shards} - 1")
      foreach(_k RANGE ${_last})
        add_test(NAME ${name}_shard${_k} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
        set_tests_properties(${name}_shard${_k} PROPERTIES LABELS ${label} COST 100
                             ENVIRONMENT "GTEST_TOTAL_SHARDS=${_shards};GTEST_SHARD_INDEX=${_k}")
      endforeach()
    endif()
  else()
    # One ctest test per test, but a listed suite runs in one process: its tests share one costly set-up.
    set(_whole "${CREEPKIT_ONE_PROCESS_SUITES_${name}}")
    set(_filter "*")
    if(_whole)
      list(TRANSFORM _whole APPEND ".*" OUTPUT_VARIABLE _patterns)
      list(JOIN _patterns ":" _joined)
      set(_filter "-${_joined}")
      foreach(_suite IN LISTS _whole)
        add_test(NAME ${name}.${_suite} COMMAND ${name} --gtest_filter=${_suite}.*
                 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
        set_tests_properties(${name}.${_suite} PROPERTIES LABELS ${label})
      endforeach()
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 300 TEST_FILTER "${_filter}" PROPERTIES LABELS ${label}
                         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endfunction()

creepkit_test_exe(test_core core fast creepkit::core)
# test_core may include libcore's internal headers (libcore/src: e.g. contact/evaluation_path.hpp, which forces
# the general per-grain path of evaluate_configuration).
target_include_directories(test_core PRIVATE ${PROJECT_SOURCE_DIR}/libcore/src)
creepkit_test_exe(test_core_slow core_slow slow creepkit::core creepkit::io)
creepkit_test_exe(test_io io fast creepkit::io HDF5::HDF5)
if(CREEPKIT_SANITIZE)
  # libhdf5 1.10 leaks on the error paths of the corrupt fuzz inputs test_io reads (tests/fuzz/lsan.supp);
  # added to each shard's environment, which already holds its GTEST_SHARD_INDEX.
  foreach(_k RANGE 2)
    set_property(TEST test_io_shard${_k} APPEND PROPERTY ENVIRONMENT
                 "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/lsan.supp" ${CREEPKIT_ASAN_UNTRUSTED})
  endforeach()
endif()
creepkit_test_exe(test_analysis analysis fast creepkit::analysis)
creepkit_test_exe(test_analysis_slow analysis_slow slow creepkit::analysis)

if(CREEPKIT_BUILD_APPS)
  creepkit_test_exe(test_apps apps fast creepkit_app_common HDF5::HDF5)
  add_dependencies(test_apps creepkit-analyze creepkit-fit creepkit-export creepkit-import)   # the command-line tests run the built program
  set(CREEPKIT_ONE_PROCESS_SUITES_test_apps_slow StudyEndToEnd)   # its tests share one study run
  creepkit_test_exe(test_apps_slow apps_slow slow creepkit::io)
  if(TARGET test_apps_slow)
    add_dependencies(test_apps_slow creepkit-creep creepkit-jam creepkit-study creepkit-analyze creepkit-fit)
  endif()
endif()

# --- io python checks ---
# Cross-checks of creepkit's H5MD files with the tools users have (Debian's /usr/bin/python3 with
# MDAnalysis and h5py), driven by a small tool executable (tests/io_tools/io_tool.cpp).
add_executable(creepkit_io_tool ${CMAKE_CURRENT_SOURCE_DIR}/io_tools/io_tool.cpp)
target_link_libraries(creepkit_io_tool PRIVATE creepkit::io creepkit_warnings)
foreach(_check IN ITEMS mdanalysis_reads_creepkit_h5md sigkilled_writer_leaves_readable_frames)
  add_test(NAME io_python_${_check}
           COMMAND /usr/bin/python3 -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/check_${_check}.py
                   $<TARGET_FILE:creepkit_io_tool> ${CMAKE_CURRENT_BINARY_DIR}/io_python)
  set_tests_properties(io_python_${_check} PROPERTIES LABELS python TIMEOUT 600
                       ENVIRONMENT "HDF5_USE_FILE_LOCKING=FALSE")
endforeach()
if(TARGET creepkit-creep AND TARGET creepkit-jam AND TARGET creepkit-study)
  # SIGKILLs at random moments, each checked bit for bit against an uninterrupted run (a killed writer's locks die).
  add_test(NAME kill_soak
           COMMAND /usr/bin/python3 -W ignore ${PROJECT_SOURCE_DIR}/scripts/kill-soak.py ${CMAKE_BINARY_DIR}/bin
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/packings/oct_n64_p1e-3_s3.h5 ${CMAKE_CURRENT_BINARY_DIR}/kill_soak
                   --creep-kills 30 --jam-kills 5 --study-kills 2 --resume-every 5 --no-fsync)
  # COST: ctest starts the most costly tests first (a fresh clone has no timing history).
  set_tests_properties(kill_soak PROPERTIES LABELS python TIMEOUT 1800 COST 60)
endif()
# --- end io python checks ---

# --- figure scripts: every scripts/plots/fig*.py on synthetic inputs in the documented layouts ---
add_test(NAME python_plots COMMAND /usr/bin/python3 -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/test_plots.py)
set_tests_properties(python_plots PROPERTIES LABELS python TIMEOUT 1800 COST 40
                     ENVIRONMENT "MPLBACKEND=Agg;HDF5_USE_FILE_LOCKING=FALSE")

# --- cmake/WriteVersion.cmake: the commit stamp that every build refreshes ---
add_test(NAME python_version_header COMMAND /usr/bin/python3 -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/test_version_header.py)
set_tests_properties(python_version_header PROPERTIES LABELS python TIMEOUT 300)

# --- scripts/relaxation.py on synthetic fixed-cell trajectories with known relaxation laws ---
add_test(NAME python_relaxation COMMAND /usr/bin/python3 -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/test_relaxation.py)
set_tests_properties(python_relaxation PROPERTIES LABELS python TIMEOUT 900 COST 10
                     ENVIRONMENT "MPLBACKEND=Agg;HDF5_USE_FILE_LOCKING=FALSE")

# --- the D_c map's analysis and figure (scripts/dc-map/analyze_map.py, scripts/plots/dc_map.py) ---
add_test(NAME python_dc_map COMMAND /usr/bin/python3 -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/test_dc_map.py)
set_tests_properties(python_dc_map PROPERTIES LABELS python TIMEOUT 900
                     ENVIRONMENT "MPLBACKEND=Agg;HDF5_USE_FILE_LOCKING=FALSE")

# --- the verdict checks of docs/reproduction.md (scripts/reproduction_checks.py, reproduction_side_by_side.py) ---
add_test(NAME python_reproduction_checks
         COMMAND /usr/bin/python3 -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/test_reproduction_checks.py)
set_tests_properties(python_reproduction_checks PROPERTIES LABELS python TIMEOUT 900
                     ENVIRONMENT "HDF5_USE_FILE_LOCKING=FALSE")
# docs/reproduction.md's tables are the committed results as the scripts render them
add_test(NAME python_reproduction_doc
         COMMAND /usr/bin/python3 -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/test_reproduction_doc.py)
set_tests_properties(python_reproduction_doc PROPERTIES LABELS python TIMEOUT 900)

# --- scripts/permute_axes.py (a packing turned about (1,1,1): the load along another axis) ---
if(TARGET creepkit-creep)
  add_test(NAME python_permute_axes
           COMMAND /usr/bin/python3 -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/test_permute_axes.py)
  set_tests_properties(python_permute_axes PROPERTIES LABELS python TIMEOUT 900
                       ENVIRONMENT "HDF5_USE_FILE_LOCKING=FALSE;CREEPKIT_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
endif()

# --- scripts/axes_average.py (a packing's volume response along its three axes, and their mean) ---
add_test(NAME python_axes_average COMMAND /usr/bin/python3 -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/test_axes_average.py)
set_tests_properties(python_axes_average PROPERTIES LABELS python TIMEOUT 900 ENVIRONMENT "HDF5_USE_FILE_LOCKING=FALSE")

# --- the Python module creepkit (python/, docs/python.md): pytest suites, numbers against creepkit-analyze ---
if(TARGET creepkit_python AND TARGET creepkit-analyze AND TARGET creepkit-creep)
  set(_work ${CMAKE_CURRENT_BINARY_DIR}/python_module)
  set(_env "PYTHONPATH=${CREEPKIT_PYTHON_DIR}" "CREEPKIT_BIN_DIR=${CMAKE_BINARY_DIR}/bin"
           "CREEPKIT_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data" "CREEPKIT_MODULE_WORK=${_work}"
           "HDF5_USE_FILE_LOCKING=FALSE" "MPLBACKEND=Agg")
  # The creepkit trajectory the suites share: 64 octahedra creeping for 20 t_0 (14 frames, contacts), < 1 s.
  add_test(NAME python_module_trajectory
           COMMAND $<TARGET_FILE:creepkit-creep> ${CMAKE_CURRENT_SOURCE_DIR}/data/packings/oct_n64_p1e-4_s4.h5
                   -o ${_work}/creep_n64.h5 --sigma-ext 2e-5 --duration 20 --frames-every 2 --frames-per-decade 5
                   --threads 1 --quiet)
  set_tests_properties(python_module_trajectory PROPERTIES LABELS python FIXTURES_SETUP creepkit_module)
  file(MAKE_DIRECTORY ${_work})
  # The figure scripts read an analysis from its CSV tables as from its HDF5 file (scripts/plots/analysis_tables.py).
  add_test(NAME python_plot_tables COMMAND /usr/bin/python3 -W ignore ${CMAKE_CURRENT_SOURCE_DIR}/python/test_plot_tables.py)
  set_tests_properties(python_plot_tables PROPERTIES LABELS python TIMEOUT 900
                       FIXTURES_REQUIRED creepkit_module ENVIRONMENT "${_env}")
  file(GLOB _suites CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/module/test_*.py)
  foreach(_suite IN LISTS _suites)
    get_filename_component(_name ${_suite} NAME_WE)
    add_test(NAME python_module_${_name}
             COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${_suite}
             WORKING_DIRECTORY ${_work})
    set_tests_properties(python_module_${_name} PROPERTIES LABELS python TIMEOUT 900
                         FIXTURES_REQUIRED creepkit_module ENVIRONMENT "${_env}")
  endforeach()
endif()

# --- source size limits: no file over 600 lines, no function over 120 (scripts/check-sizes.py) ---
# The directories held to the limits; the list grows as the other sources meet them.
set(CREEPKIT_SIZE_CHECKED_PATHS ${PROJECT_SOURCE_DIR}/libcore/src ${PROJECT_SOURCE_DIR}/libcore/types/src
    ${PROJECT_SOURCE_DIR}/libanalysis/src ${PROJECT_SOURCE_DIR}/apps ${PROJECT_SOURCE_DIR}/python/src)
add_test(NAME source_sizes COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-sizes.py ${CREEPKIT_SIZE_CHECKED_PATHS})
set_tests_properties(source_sizes PROPERTIES LABELS fast)

# --- the analysis boundary: libanalysis reaches libcore's value types (creepkit::types) only ---
# A file that links creepkit::analysis alone and includes a dynamics header must fail to compile: the test
# builds it and passes on the compiler's missing-header error.
add_library(analysis_boundary_probe OBJECT EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/boundary/analysis_includes_dynamics.cpp)
target_link_libraries(analysis_boundary_probe PRIVATE creepkit::analysis)
add_test(NAME analysis_cannot_include_dynamics
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target analysis_boundary_probe)
set_tests_properties(analysis_cannot_include_dynamics PROPERTIES LABELS fast
                     PASS_REGULAR_EXPRESSION "dynamics/backend\\.hpp[:']* (No such file|file not found)")

# --- creepkit as an installed CMake package and as a subproject (label install) ---
add_subdirectory(package)
