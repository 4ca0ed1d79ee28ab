# cmake -DSOURCE_DIR=... -DGIT_EXECUTABLE=... -DPROJECT_VERSION=... -DINPUT=version.hpp.in -DOUTPUT=version.hpp
#       -P WriteVersion.cmake
# Writes OUTPUT from INPUT with the source tree's commit (`git describe --always --dirty --abbrev=12`, or
# "unknown" without git or outside a checkout). configure_file leaves OUTPUT untouched when its content is
# the same, so running this at every build recompiles nothing until the commit (or the dirty flag) changes.
set(CREEPKIT_GIT_COMMIT "unknown")
if(GIT_EXECUTABLE AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY "${SOURCE_DIR}"
                  OUTPUT_VARIABLE _commit OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE _rc ERROR_QUIET)
  if(_rc EQUAL 0 AND _commit)
    set(CREEPKIT_GIT_COMMIT "${_commit}")
  endif()
endif()
configure_file("${INPUT}" "${OUTPUT}" @ONLY)
