# project_warnings: an INTERFACE target every creepkit target links PRIVATE.
add_library(creepkit_warnings INTERFACE)
target_compile_options(creepkit_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(NOT CREEPKIT_SANITIZE)
  # Release (and any non-sanitizer) build: warnings are errors.
  target_compile_options(creepkit_warnings INTERFACE -Werror)
else()
  # Sanitizer build. -Werror stays on, with these exceptions (and only these), each for a reason:
  #  -Wno-error=maybe-uninitialized: GCC 12 with -fsanitize=address reports false positives inside
  #     inlined Eigen fixed-size expressions (Eigen/src/Core/AssignEvaluator.h); the Release build, which
  #     keeps the warning as an error, is the one that guards our own code.
  #  -Wno-error=array-bounds / stringop-overflow: the same GCC 12 + ASan instrumentation false positives
  #     on Eigen fixed-size storage and std::vector growth (GCC bugs 105762, 106297).
  #  These are GCC options (Clang, which `make test` uses for this build, rejects unknown warning options
  #  under -Werror and needs none of them).
  target_compile_options(creepkit_warnings INTERFACE -Werror)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(creepkit_warnings INTERFACE -Wno-error=maybe-uninitialized
                           -Wno-error=array-bounds -Wno-error=stringop-overflow)
  endif()
endif()

if(CREEPKIT_SANITIZE)
  # Every UBSan check except two: `null` and `alignment` check each reference binding and each pointer use,
  # which in Eigen's expression templates is nearly every line, and they doubled the compile time of the
  # sanitizer build (one libcore translation unit: 59 CPU-s with them, 27 without; docs/benchmarks.md). A
  # null dereference still stops the test with AddressSanitizer's SEGV report and stack, and a misaligned
  # Eigen packet load faults the same way; signed overflow, shifts, bounds, object size, float casts,
  # pointer overflow, enum/bool loads, missing returns and the rest stay on.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=null,alignment -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(CREEPKIT_FUZZ)
  # The fuzzing build (make fuzz, docs/fuzzing.md): every object carries libFuzzer's coverage hooks and the
  # same sanitizers as CREEPKIT_SANITIZE (the same UBSan checks, for the same reasons); the fuzz programs
  # alone link libFuzzer's main (tests/fuzz/CMakeLists.txt).
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CREEPKIT_FUZZ needs Clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  if(CREEPKIT_SANITIZE)
    message(FATAL_ERROR "CREEPKIT_FUZZ already builds with ASan + UBSan: leave CREEPKIT_SANITIZE off")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=null,alignment -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
