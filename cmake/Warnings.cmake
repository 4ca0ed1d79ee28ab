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
  target_compile_options(creepkit_warnings INTERFACE -Werror -Wno-error=maybe-uninitialized
                         -Wno-error=array-bounds -Wno-error=stringop-overflow)
endif()

if(CREEPKIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
