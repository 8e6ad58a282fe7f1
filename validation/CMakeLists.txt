# icedem_validation: `icedem validate` as a library (docs/validation.md): the reference
# numbers (references.cc, the one table), the signal analysis, the job runner and the
# report builder. The server's `validate` command is a thin CLI over it.
file(GLOB ICEDEM_VALIDATION_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
add_library(icedem_validation STATIC ${ICEDEM_VALIDATION_SOURCES})
target_link_libraries(icedem_validation PUBLIC icedem_api icedem_core Threads::Threads
                                               icedem_options)
