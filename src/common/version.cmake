# Writes version.h from version.h.in with the source tree's current `git describe`, at build
# time, so that a binary built after a commit says which commit it is (a configure-time value
# went stale: outputs of 57b62d6 were stamped 571975c). configure_file leaves the file alone
# when its text is unchanged, so its one includer (provenance.cpp) recompiles only after a change.
#   cmake -DSOURCE_DIR=... -DIN=version.h.in -DOUT=.../version.h -DPROJECT_VERSION=...
#         -DCMAKE_BUILD_TYPE=... -P version.cmake
execute_process(COMMAND git -C ${SOURCE_DIR} describe --always --dirty --abbrev=12
                OUTPUT_VARIABLE ROUGHVIB_GIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ROUGHVIB_GIT)
  set(ROUGHVIB_GIT "unknown")
endif()
configure_file(${IN} ${OUT} @ONLY)
