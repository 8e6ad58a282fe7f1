include(GoogleTest)

# One test executable per module; every *_test.cc in the module's folder is part of it.
function(icedem_module_tests module)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cc")
  if(NOT sources)
    return()
  endif()
  add_executable(${module}_tests ${sources})
  target_link_libraries(${module}_tests PRIVATE ${ARGN} GTest::gtest GTest::gtest_main
                                                GTest::gmock icedem_options)
  target_include_directories(${module}_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  # ICEDEM_<module>_TEST_FILTER: a gtest filter of what CTest gets one test per case of.
  set(filter_args)
  if(DEFINED ICEDEM_${module}_TEST_FILTER)
    set(filter_args TEST_FILTER "${ICEDEM_${module}_TEST_FILTER}")
  endif()
  gtest_discover_tests(${module}_tests ${filter_args} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "ICEDEM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

icedem_module_tests(core icedem_core icedem_thread_pool)
# core/ names bad inputs by FieldId; no JSON Pointer string literal may appear in it
# (api/field_paths.cc maps the ids). The lexer's own check runs first.
add_test(NAME core.no_json_pointers_self_test
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/core/no_json_pointers_test.py" --self-test)
add_test(NAME core.no_json_pointers
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/core/no_json_pointers_test.py"
                 "${PROJECT_SOURCE_DIR}/core")
set_tests_properties(core.no_json_pointers_self_test core.no_json_pointers PROPERTIES TIMEOUT 60)
icedem_module_tests(api icedem_api)
# The storage suites run on SQLite and on PostgreSQL (support/store_backends.h). CTest
# runs each case in a process of its own; a PostgreSQL case would start a cluster each
# time (initdb, about a second), so the PostgreSQL cases run together in one process
# with one cluster: storage.postgres. It is reported skipped where PostgreSQL is absent.
set(ICEDEM_storage_TEST_FILTER "-*/postgres:PostgresJobStore*")
icedem_module_tests(storage icedem_storage)
add_test(NAME storage.postgres COMMAND storage_tests --gtest_filter=*/postgres:PostgresJobStore*)
set_tests_properties(storage.postgres PROPERTIES TIMEOUT 600
                     SKIP_REGULAR_EXPRESSION "PostgreSQL tests skipped")
icedem_module_tests(validation icedem_validation)
# The server tests drive the service with cpp-httplib as their HTTP client.
icedem_module_tests(server icedem_server_lib PkgConfig::HTTPLIB)

# deploy/: the Kubernetes, compose and Docker files read back (python3-yaml), and the nginx
# config through `nginx -t` (Debian's nginx); each skips, saying why, without its tool.
add_test(NAME deploy.manifests
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/deploy/manifests_test.py"
                 "${PROJECT_SOURCE_DIR}/deploy")
add_test(NAME deploy.nginx_config
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/deploy/nginx_config_test.py"
                 "${PROJECT_SOURCE_DIR}/deploy/nginx/icedem.conf")
set_tests_properties(deploy.manifests deploy.nginx_config
                     PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77)
# Three `icedem serve --store postgresql://...` on a throwaway PostgreSQL cluster behind
# Debian's nginx with deploy/nginx/icedem.conf: 300 jobs from 8 clients with one server
# killed, then a database restart (about a minute); skipped without PostgreSQL or nginx.
add_test(NAME server.several_servers_behind_nginx
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/server/multi_server_test.py"
                 $<TARGET_FILE:icedem> "${PROJECT_SOURCE_DIR}/deploy/nginx/icedem.conf")
set_tests_properties(server.several_servers_behind_nginx
                     PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt")
  add_subdirectory(cli)
endif()

# core/extremes.h against SciPy, live: the Gumbel fit, its goodness of fit and profile
# intervals (Debian's python3-scipy from scripts/setup.sh --test; skipped without it).
add_executable(gumbel_tool "${CMAKE_CURRENT_SOURCE_DIR}/core/gumbel_tool.cc")
target_link_libraries(gumbel_tool PRIVATE icedem_core icedem_options)
find_program(ICEDEM_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ICEDEM_SYSTEM_PYTHON)
  find_program(ICEDEM_SYSTEM_PYTHON NAMES python3)
endif()
add_test(NAME core.gumbel_against_scipy
         COMMAND "${ICEDEM_SYSTEM_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/core/gumbel_scipy_test.py"
                 $<TARGET_FILE:gumbel_tool>)
set_tests_properties(core.gumbel_against_scipy PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
