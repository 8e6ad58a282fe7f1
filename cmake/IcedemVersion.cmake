# Version string = project version + `git describe` of the source tree (when it is a git checkout).
find_package(Git QUIET)
set(ICEDEM_GIT_DESCRIBE "")
if(GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
  execute_process(
    COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --tags
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    OUTPUT_VARIABLE ICEDEM_GIT_DESCRIBE
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
if(ICEDEM_GIT_DESCRIBE)
  set(ICEDEM_VERSION_STRING "${PROJECT_VERSION}+${ICEDEM_GIT_DESCRIBE}")
else()
  set(ICEDEM_VERSION_STRING "${PROJECT_VERSION}")
endif()
configure_file("${PROJECT_SOURCE_DIR}/cmake/version.h.in"
               "${PROJECT_BINARY_DIR}/generated/icedem/version.h" @ONLY)
