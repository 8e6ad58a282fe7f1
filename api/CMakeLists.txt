# icedem_api: JSON schema, validation with field paths, defaults, result serialisation.
file(GLOB ICEDEM_API_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
add_library(icedem_api STATIC ${ICEDEM_API_SOURCES})
target_link_libraries(icedem_api PUBLIC icedem_core nlohmann_json::nlohmann_json icedem_options)
