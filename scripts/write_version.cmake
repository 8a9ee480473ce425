# Writes the version header at every build (cmake -P), so a binary names the commit it was built
# from even when the build directory was configured at an older one. configure_file rewrites the
# header only when its text changes, so an unchanged commit recompiles nothing.
# Inputs (-D): TEMPLATE, OUTPUT, SOURCE_DIR, GIT_EXECUTABLE (may be empty), PROJECT_VERSION,
# FIELDTRACK_BUILD_FLAVOUR.
set(FIELDTRACK_GIT_COMMIT "unknown")
if(GIT_EXECUTABLE)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE rc ERROR_QUIET)
  if(rc EQUAL 0)
    set(FIELDTRACK_GIT_COMMIT ${commit})
    # Tracked files changed since that commit: the binary is not exactly that commit.
    execute_process(COMMAND ${GIT_EXECUTABLE} status --porcelain --untracked-files=no
                    WORKING_DIRECTORY ${SOURCE_DIR}
                    OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE
                    RESULT_VARIABLE rc ERROR_QUIET)
    if(rc EQUAL 0 AND NOT changes STREQUAL "")
      string(APPEND FIELDTRACK_GIT_COMMIT "-dirty")
    endif()
  endif()
endif()
configure_file(${TEMPLATE} ${OUTPUT} @ONLY)
