# icedem_core: the DEM engine. No JSON, no SQL, no sockets, no threads.
file(GLOB ICEDEM_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
add_library(icedem_core STATIC ${ICEDEM_CORE_SOURCES})
target_include_directories(icedem_core PUBLIC "${PROJECT_SOURCE_DIR}"
                                              "${PROJECT_BINARY_DIR}/generated")
target_link_libraries(icedem_core PUBLIC icedem_options Boost::headers)
