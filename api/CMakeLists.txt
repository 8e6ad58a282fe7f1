# icedem_api: JSON schema, validation with field paths, defaults, result serialisation.
file(GLOB ICEDEM_API_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
# The presets (presets/*.json) and the study presets (presets/studies/*.json) embedded as
# generated sources.
set(ICEDEM_PRESET_SOURCE "${CMAKE_CURRENT_BINARY_DIR}/preset_files.cc")
icedem_embed_json("${ICEDEM_PRESET_SOURCE}" "${PROJECT_SOURCE_DIR}/presets")
set(ICEDEM_STUDY_PRESET_SOURCE "${CMAKE_CURRENT_BINARY_DIR}/study_preset_files.cc")
icedem_embed_json("${ICEDEM_STUDY_PRESET_SOURCE}" "${PROJECT_SOURCE_DIR}/presets/studies"
                  FUNCTION embedded_study_preset_files)
add_library(icedem_api STATIC ${ICEDEM_API_SOURCES} "${ICEDEM_PRESET_SOURCE}"
                              "${ICEDEM_STUDY_PRESET_SOURCE}")
target_link_libraries(icedem_api PUBLIC icedem_core nlohmann_json::nlohmann_json icedem_options)

# The scenario's parameter table of docs/api.md, generated from the field table (the
# test docs.api_scenario_table checks that the file holds it).
add_executable(icedem_scenario_table tools/scenario_table.cc)
target_link_libraries(icedem_scenario_table PRIVATE icedem_api icedem_options)
