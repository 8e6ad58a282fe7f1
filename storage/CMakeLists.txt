# icedem_storage: the job store (SQLite now; a second backend later behind one interface).
file(GLOB ICEDEM_STORAGE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
add_library(icedem_storage STATIC ${ICEDEM_STORAGE_SOURCES})
target_link_libraries(icedem_storage PUBLIC icedem_core SQLite::SQLite3 icedem_options)
