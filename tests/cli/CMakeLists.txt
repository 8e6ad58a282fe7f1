# End-to-end tests of the `icedem` executable as a user runs it.
add_test(NAME cli.serve_health_and_sigterm
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/serve_sigterm_test.sh" $<TARGET_FILE:icedem>)
add_test(NAME cli.series_streamed
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/series_stream_test.sh" $<TARGET_FILE:icedem>)
set_tests_properties(cli.series_streamed PROPERTIES TIMEOUT 120)
add_test(NAME cli.help_and_version
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/help_version_test.sh" $<TARGET_FILE:icedem>)
set_tests_properties(cli.serve_health_and_sigterm cli.help_and_version PROPERTIES TIMEOUT 60)
add_test(NAME cli.run_and_presets
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh" $<TARGET_FILE:icedem>)
set_tests_properties(cli.run_and_presets PROPERTIES TIMEOUT 120)
add_test(NAME cli.kill9_restart_same_results
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/restart_test.py" $<TARGET_FILE:icedem>)
set_tests_properties(cli.kill9_restart_same_results PROPERTIES TIMEOUT 300)
# The Python client (clients/python) and clients/curl/submit-and-wait.sh against a
# real `icedem serve` on a loopback port it chooses (tests/cli/icedem_server.py starts it).
add_test(NAME clients.python_client_and_curl_script
         COMMAND python3 "${PROJECT_SOURCE_DIR}/tests/clients/test_python_client.py" $<TARGET_FILE:icedem>)
set_tests_properties(clients.python_client_and_curl_script PROPERTIES TIMEOUT 120)
# clients/python installed offline into a temporary venv (pip --no-index
# --no-build-isolation; Debian's python3-setuptools, python3-wheel and python3-venv, which
# scripts/setup.sh --test installs), then its study calls and clients/curl/study.sh
# against a real `icedem serve`; the DataFrame check skips, saying so, without pandas.
add_test(NAME clients.python_package_and_study_script
         COMMAND python3 "${PROJECT_SOURCE_DIR}/tests/clients/test_python_package.py" $<TARGET_FILE:icedem>)
set_tests_properties(clients.python_package_and_study_script PROPERTIES TIMEOUT 300)
# `icedem validate --quick`: the reference cases of docs/model.md §6 meet their checks
# (a few seconds in a release build; the timeout allows for sanitizer builds).
add_test(NAME cli.validate_quick
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/validate_test.sh" $<TARGET_FILE:icedem>)
set_tests_properties(cli.validate_quick PROPERTIES TIMEOUT 600)
# The web page in headless Chromium (scripts/setup.sh --test installs it; without it
# the test is not registered, and configuring says so).
find_program(ICEDEM_CHROMIUM NAMES chromium chromium-browser)
if(ICEDEM_CHROMIUM)
  add_test(NAME clients.web_page_in_chromium
           COMMAND python3 "${PROJECT_SOURCE_DIR}/tests/clients/test_web_page.py"
                   $<TARGET_FILE:icedem> "${ICEDEM_CHROMIUM}")
  set_tests_properties(clients.web_page_in_chromium PROPERTIES TIMEOUT 300)
else()
  message(STATUS "chromium not found: the web page's browser test is not registered "
                 "(scripts/setup.sh --test installs it)")
endif()
# A TypeScript client: openapi-typescript's types from GET /v1/openapi.json accept a
# partial request and refuse wrong ones under tsc. Needs node and npm (scripts/setup.sh
# --test installs them) and, on its first run, the npm registry; skipped otherwise, saying
# why. The packages are cached in the build tree, so reruns are offline.
add_test(NAME clients.typescript_types
         COMMAND python3 "${PROJECT_SOURCE_DIR}/tests/clients/test_typescript_client.py"
                 $<TARGET_FILE:icedem> "${CMAKE_BINARY_DIR}/typescript-client")
set_tests_properties(clients.typescript_types PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
# The served OpenAPI document against an independent OpenAPI 3.0 validator
# (openapi-spec-validator, pip); skipped, saying why, where python3 lacks it.
add_test(NAME clients.openapi_spec_valid
         COMMAND python3 "${PROJECT_SOURCE_DIR}/tests/clients/test_openapi_spec.py"
                 $<TARGET_FILE:icedem>)
set_tests_properties(clients.openapi_spec_valid PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
# docs/api.md's scenario table is the one the field table gives (api/scenario_docs.h);
# the failure says how to regenerate it.
add_test(NAME docs.api_scenario_table
         COMMAND $<TARGET_FILE:icedem_scenario_table> --check "${PROJECT_SOURCE_DIR}/docs/api.md")
set_tests_properties(docs.api_scenario_table PROPERTIES TIMEOUT 60)
# The C++ sources are laid out as .clang-format says (warnings as errors' sibling).
add_test(NAME format.clang_format
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/format_test.sh" "${PROJECT_SOURCE_DIR}")
set_tests_properties(format.clang_format PROPERTIES TIMEOUT 120)
add_test(NAME cli.install_and_systemd_unit
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh" "${CMAKE_BINARY_DIR}")
set_tests_properties(cli.install_and_systemd_unit PROPERTIES TIMEOUT 120)
# `icedem token new` and `icedem serve --tokens` (bearer tokens), and the loopback rule
# without tokens.
add_test(NAME cli.tokens
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/token_test.py" $<TARGET_FILE:icedem>)
set_tests_properties(cli.tokens PROPERTIES TIMEOUT 120)
# Crash, hang and starvation cases of hostile clients against a real `icedem serve` (each then
# checks that the process is up and health answers within 1 s), and a damaged store
# refused at start; under a minute.
add_test(NAME cli.hostile_clients
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/hostile_test.py" $<TARGET_FILE:icedem>)
set_tests_properties(cli.hostile_clients PROPERTIES TIMEOUT 600)
# Cost limits and poison jobs on the real executable.
add_test(NAME cli.cost_limits_and_poison_jobs
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/poison_limits_test.py" $<TARGET_FILE:icedem>)
set_tests_properties(cli.cost_limits_and_poison_jobs PROPERTIES TIMEOUT 180)
# The README's curl lines against a real `icedem serve`: they follow the job their POST made.
add_test(NAME cli.readme_curl_lines
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/readme_curl_test.py" $<TARGET_FILE:icedem>
                 "${PROJECT_SOURCE_DIR}/README.md")
set_tests_properties(cli.readme_curl_lines PROPERTIES TIMEOUT 120)
# `icedem study`: a local sweep's table equals its runs, whatever the thread count.
add_test(NAME cli.study_local
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/study_test.py" $<TARGET_FILE:icedem>)
set_tests_properties(cli.study_local PROPERTIES TIMEOUT 300)
# `icedem serve --db :memory:` (no file written, a job's summary as on a file store) and
# the server id in the probes and /metrics.
add_test(NAME cli.memory_store
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/memory_store_test.py" $<TARGET_FILE:icedem>)
set_tests_properties(cli.memory_store PROPERTIES TIMEOUT 120)
# docs/integration.md's CI script, run from the document (icedem serve --db :memory:,
# ready, a small job, its summary against a stored one).
add_test(NAME docs.integration_script
         COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/integration_doc_test.py" $<TARGET_FILE:icedem>
                 "${PROJECT_SOURCE_DIR}/docs/integration.md")
set_tests_properties(docs.integration_script PROPERTIES TIMEOUT 180)
# The Debian package: `--target package` on this build tree (in CI everything is built
# by then, so this only packages), then unpacked into a temporary root (dpkg -x) whose
# binary runs a preset.
add_test(NAME package.build COMMAND "${CMAKE_COMMAND}" --build "${CMAKE_BINARY_DIR}" --target package)
add_test(NAME package.deb_installs_and_runs
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh" "${CMAKE_BINARY_DIR}"
                 $<TARGET_FILE:icedem>)
set_tests_properties(package.build PROPERTIES FIXTURES_SETUP icedem_deb TIMEOUT 600)
set_tests_properties(package.deb_installs_and_runs PROPERTIES FIXTURES_REQUIRED icedem_deb
                                                              TIMEOUT 300)
