# icedem_core: the DEM engine. No JSON, no SQL, no sockets, no threads.
file(GLOB ICEDEM_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
add_library(icedem_core STATIC ${ICEDEM_CORE_SOURCES})
target_include_directories(icedem_core PUBLIC "${PROJECT_SOURCE_DIR}"
                                              "${PROJECT_BINARY_DIR}/generated")
target_link_libraries(icedem_core PUBLIC icedem_options Boost::headers)

# The worker pool the callers of World hand it (core/parallel.h). Its own library, so
# that icedem_core itself stays free of threads: core/threads/ is not in the glob above.
add_library(icedem_thread_pool STATIC "${CMAKE_CURRENT_SOURCE_DIR}/threads/thread_pool.cc")
target_link_libraries(icedem_thread_pool PUBLIC icedem_core Threads::Threads)
