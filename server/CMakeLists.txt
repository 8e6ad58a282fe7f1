# icedem_server_lib: HTTP routes, job queue, workers, CLI; `icedem` is main.cc on top.
file(GLOB ICEDEM_SERVER_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
list(REMOVE_ITEM ICEDEM_SERVER_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/main.cc")
add_library(icedem_server_lib STATIC ${ICEDEM_SERVER_SOURCES})
target_link_libraries(icedem_server_lib PUBLIC icedem_api icedem_storage PkgConfig::HTTPLIB
                                               Threads::Threads icedem_options)

add_executable(icedem main.cc)
target_link_libraries(icedem PRIVATE icedem_server_lib icedem_options)
