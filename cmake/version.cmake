# Writes OUT (a C++ source with the build's provenance) from IN at every build, rewriting it
# only when something changed, so that a commit without a reconfigure still shows in --version.
# Called with -DIN=... -DOUT=... -DSOURCE_DIR=... -DAF_VERSION=... -DAF_BUILD=...
find_package(Git QUIET)
set(AF_COMMIT "unknown")
if(GIT_FOUND AND EXISTS "${SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" describe --always --dirty --abbrev=12
                  OUTPUT_VARIABLE AF_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT AF_COMMIT)
    set(AF_COMMIT "unknown")
  endif()
endif()
configure_file("${IN}" "${OUT}" @ONLY)
