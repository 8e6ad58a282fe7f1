# icedem_server_lib: HTTP routes, job queue, workers, CLI; `icedem` is main.cc on top.
file(GLOB ICEDEM_SERVER_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
list(REMOVE_ITEM ICEDEM_SERVER_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/main.cc")
# clients/web/index.html becomes a C++ raw string literal; CMake re-runs (and rebuilds
# the one file) when the page changes, and leaves it alone otherwise.
set(ICEDEM_WEB_PAGE "${PROJECT_SOURCE_DIR}/clients/web/index.html")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${ICEDEM_WEB_PAGE}")
file(READ "${ICEDEM_WEB_PAGE}" ICEDEM_WEB_PAGE_HTML)
string(FIND "${ICEDEM_WEB_PAGE_HTML}" ")icedem_page\"" ICEDEM_WEB_PAGE_CLASH)
if(NOT ICEDEM_WEB_PAGE_CLASH EQUAL -1)
  message(FATAL_ERROR "clients/web/index.html contains the raw string delimiter )icedem_page\"")
endif()
# The page's one inline script is allowed by its SHA-256 in the Content-Security-Policy
# (server/web_page.cc computes it from the embedded page): it must have one.
string(FIND "${ICEDEM_WEB_PAGE_HTML}" "<script>" ICEDEM_WEB_SCRIPT_BEGIN)
string(FIND "${ICEDEM_WEB_PAGE_HTML}" "</script>" ICEDEM_WEB_SCRIPT_END)
if(ICEDEM_WEB_SCRIPT_BEGIN EQUAL -1 OR ICEDEM_WEB_SCRIPT_END EQUAL -1)
  message(FATAL_ERROR "clients/web/index.html must hold one <script>...</script>")
endif()
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/web_page_data.cc.new"
     "// Generated from clients/web/index.html by server/CMakeLists.txt. Do not edit.\n"
     "#include \"server/web_page.h\"\n\n"
     "namespace icedem::server {\n\n"
     "std::string_view web_page_html() {\n"
     "  static constexpr char kPage[] = R\"icedem_page(${ICEDEM_WEB_PAGE_HTML})icedem_page\";\n"
     "  return {kPage, sizeof kPage - 1};\n"
     "}\n\n"
     "}  // namespace icedem::server\n")
configure_file("${CMAKE_CURRENT_BINARY_DIR}/web_page_data.cc.new"
               "${CMAKE_CURRENT_BINARY_DIR}/web_page_data.cc" COPYONLY)
list(APPEND ICEDEM_SERVER_SOURCES "${CMAKE_CURRENT_BINARY_DIR}/web_page_data.cc")
# The static part of the OpenAPI document (server/openapi/*.json), embedded as the
# presets are (server/openapi_files.h): nothing is installed for it.
set(ICEDEM_OPENAPI_SOURCE "${CMAKE_CURRENT_BINARY_DIR}/openapi_files.cc")
icedem_embed_json("${ICEDEM_OPENAPI_SOURCE}" "${CMAKE_CURRENT_SOURCE_DIR}/openapi"
                  FUNCTION embedded_openapi_files HEADER server/openapi_files.h
                  NAMESPACE icedem::server)
list(APPEND ICEDEM_SERVER_SOURCES "${ICEDEM_OPENAPI_SOURCE}")

add_library(icedem_server_lib STATIC ${ICEDEM_SERVER_SOURCES})
target_link_libraries(icedem_server_lib PUBLIC icedem_api icedem_storage icedem_validation icedem_thread_pool
                                               Boost::headers
                                               Threads::Threads icedem_options
                                        PRIVATE OpenSSL::Crypto)

add_executable(icedem main.cc)
target_link_libraries(icedem PRIVATE icedem_server_lib icedem_options)

# `cmake --install build/release --prefix /usr/local`: the executable (the web page is
# inside it), the user documentation and the systemd unit (deploy/README.md).
include(GNUInstallDirs)
install(TARGETS icedem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs/api.md
              ${PROJECT_SOURCE_DIR}/docs/scenarios.md ${PROJECT_SOURCE_DIR}/docs/units.md
              ${PROJECT_SOURCE_DIR}/docs/integration.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/deploy/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}
        RENAME deploy.md)
# The systemd unit names the executable by its path: written at install time with the
# prefix of that install (cmake --install --prefix P, or /usr in the Debian package), to
# lib/systemd/system (where systemd looks under /usr and /usr/local) and, as before, to
# share/icedem.
install(CODE "
  file(READ \"${PROJECT_SOURCE_DIR}/deploy/systemd/icedem.service\" unit)
  string(REPLACE \"/usr/local/\" \"\${CMAKE_INSTALL_PREFIX}/\" unit \"\${unit}\")
  foreach(dir lib/systemd/system ${CMAKE_INSTALL_DATADIR}/icedem)
    file(WRITE \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/\${dir}/icedem.service\" \"\${unit}\")
    message(STATUS \"Installing: \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/\${dir}/icedem.service\")
  endforeach()
")
