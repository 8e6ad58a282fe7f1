# icedem_validation: `icedem validate` as a library (docs/validation.md): the reference
# numbers (references.json, the one table, embedded as the presets are), the signal
# analysis, the job runner and the report builder. The server's `validate` command is a
# thin CLI over it.
file(GLOB ICEDEM_VALIDATION_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
set(ICEDEM_REFERENCE_SOURCE "${CMAKE_CURRENT_BINARY_DIR}/reference_files.cc")
icedem_embed_json("${ICEDEM_REFERENCE_SOURCE}" "${CMAKE_CURRENT_SOURCE_DIR}"
                  FUNCTION embedded_reference_files HEADER validation/reference_files.h
                  NAMESPACE icedem::validation)
add_library(icedem_validation STATIC ${ICEDEM_VALIDATION_SOURCES} "${ICEDEM_REFERENCE_SOURCE}")
target_link_libraries(icedem_validation PUBLIC icedem_api icedem_core Threads::Threads
                                               icedem_options)
