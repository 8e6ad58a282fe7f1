# icedem_storage: the job store behind one interface (storage/job_store.h), on SQLite
# (embedded, the default) and on PostgreSQL through libpq (several servers on one
# database). Both backends are in the one library: `icedem serve` picks one at start.
file(GLOB ICEDEM_STORAGE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)
add_library(icedem_storage STATIC ${ICEDEM_STORAGE_SOURCES})
target_link_libraries(icedem_storage PUBLIC icedem_core SQLite::SQLite3 PkgConfig::LIBPQ
                                            icedem_options)
