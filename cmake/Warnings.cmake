# project_warnings: an INTERFACE target every creepkit target links PRIVATE.
add_library(creepkit_warnings INTERFACE)
target_compile_options(creepkit_warnings INTERFACE -Wall -Wextra -Wpedantic)
# Warnings are errors in creepkit's own builds (CREEPKIT_WARNINGS_AS_ERRORS, on when creepkit is the top-level
# project), never in a parent project's build of it, whose compiler may warn about more.
if(CREEPKIT_WARNINGS_AS_ERRORS)
  target_compile_options(creepkit_warnings INTERFACE -Werror)
  if(CREEPKIT_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # Sanitizer build with GCC: warnings stay errors but for three, where GCC 12's ASan instrumentation gives
    # false positives in Eigen and std::vector (GCC bugs 105762, 106297).
    target_compile_options(creepkit_warnings INTERFACE -Wno-error=maybe-uninitialized
                           -Wno-error=array-bounds -Wno-error=stringop-overflow)
  endif()
endif()

if(CREEPKIT_SANITIZE)
  # UBSan without null and alignment, which double the build (Eigen); ASan still reports a null dereference.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=null,alignment -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(CREEPKIT_FUZZ)
  # make fuzz (docs/fuzzing.md): libFuzzer's coverage hooks in every object, with the sanitizer flags above.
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
