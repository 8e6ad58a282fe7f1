# icedem_api: JSON schema, validation with field paths, defaults, result serialisation.
file(GLOB ICEDEM_API_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
# The presets (presets/*.json) embedded as a generated source.
file(GLOB ICEDEM_PRESET_FILES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/presets/*.json")
set(ICEDEM_PRESET_SOURCE "${CMAKE_CURRENT_BINARY_DIR}/preset_files.cc")
add_custom_command(
  OUTPUT "${ICEDEM_PRESET_SOURCE}"
  COMMAND "${CMAKE_COMMAND}" -DDIR=${PROJECT_SOURCE_DIR}/presets -DOUT=${ICEDEM_PRESET_SOURCE}
          -P "${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake"
  DEPENDS ${ICEDEM_PRESET_FILES} "${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake"
  COMMENT "Embedding presets/*.json"
  VERBATIM)
# The study presets (presets/studies/*.json), the same way.
file(GLOB ICEDEM_STUDY_PRESET_FILES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/presets/studies/*.json")
set(ICEDEM_STUDY_PRESET_SOURCE "${CMAKE_CURRENT_BINARY_DIR}/study_preset_files.cc")
add_custom_command(
  OUTPUT "${ICEDEM_STUDY_PRESET_SOURCE}"
  COMMAND "${CMAKE_COMMAND}" -DDIR=${PROJECT_SOURCE_DIR}/presets/studies
          -DOUT=${ICEDEM_STUDY_PRESET_SOURCE} -DFUNCTION=embedded_study_preset_files
          -P "${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake"
  DEPENDS ${ICEDEM_STUDY_PRESET_FILES} "${PROJECT_SOURCE_DIR}/cmake/EmbedPresets.cmake"
  COMMENT "Embedding presets/studies/*.json"
  VERBATIM)
add_library(icedem_api STATIC ${ICEDEM_API_SOURCES} "${ICEDEM_PRESET_SOURCE}"
                              "${ICEDEM_STUDY_PRESET_SOURCE}")
target_link_libraries(icedem_api PUBLIC icedem_core nlohmann_json::nlohmann_json icedem_options)

# The scenario's parameter table of docs/api.md, generated from the field table (the
# test docs.api_scenario_table checks that the file holds it).
add_executable(icedem_scenario_table tools/scenario_table.cc)
target_link_libraries(icedem_scenario_table PRIVATE icedem_api icedem_options)
