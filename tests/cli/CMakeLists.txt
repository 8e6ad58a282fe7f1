# End-to-end tests of the `icedem` executable as a user runs it.

# icedem_cli_test(NAME TIMEOUT_S SCRIPT [ARGS...]): SCRIPT (a path under tests/) run against
# the built executable, under bash for .sh and python3 otherwise, with $<TARGET_FILE:icedem>
# as its first argument and then ARGS; it fails after TIMEOUT_S seconds.
function(icedem_cli_test name timeout_s script)
  get_filename_component(path "${script}" ABSOLUTE BASE_DIR "${PROJECT_SOURCE_DIR}/tests")
  if(script MATCHES "\\.sh$")
    set(interpreter bash)
  else()
    set(interpreter python3)
  endif()
  add_test(NAME ${name} COMMAND ${interpreter} "${path}" $<TARGET_FILE:icedem> ${ARGN})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${timeout_s})
endfunction()

icedem_cli_test(cli.serve_health_and_sigterm 60 cli/serve_sigterm_test.sh)
icedem_cli_test(cli.series_streamed 120 cli/series_stream_test.sh)
icedem_cli_test(cli.help_and_version 60 cli/help_version_test.sh)
icedem_cli_test(cli.run_and_presets 120 cli/run_test.sh)
icedem_cli_test(cli.kill9_restart_same_results 300 cli/restart_test.py)
# The Python client (clients/python) and clients/curl/submit-and-wait.sh against a
# real `icedem serve` on a loopback port it chooses (tests/cli/icedem_server.py starts it).
icedem_cli_test(clients.python_client_and_curl_script 120 clients/test_python_client.py)
# clients/python installed offline into a temporary venv (pip --no-index
# --no-build-isolation; Debian's python3-setuptools, python3-wheel and python3-venv, which
# scripts/setup.sh --test installs), then its study calls and clients/curl/study.sh
# against a real `icedem serve`; the DataFrame check skips, saying so, without pandas.
icedem_cli_test(clients.python_package_and_study_script 300 clients/test_python_package.py)
# `icedem validate --quick`: the reference cases of docs/model.md §6 meet their checks
# (a few seconds in a release build; the timeout allows for sanitizer builds).
icedem_cli_test(cli.validate_quick 600 cli/validate_test.sh)
# The web page in headless Chromium (scripts/setup.sh --test installs it; without it
# the test is not registered, and configuring says so).
find_program(ICEDEM_CHROMIUM NAMES chromium chromium-browser)
if(ICEDEM_CHROMIUM)
  icedem_cli_test(clients.web_page_in_chromium 300 clients/test_web_page.py "${ICEDEM_CHROMIUM}")
else()
  message(STATUS "chromium not found: the web page's browser test is not registered "
                 "(scripts/setup.sh --test installs it)")
endif()
# A TypeScript client: openapi-typescript's types from GET /v1/openapi.json accept a
# partial request and refuse wrong ones under tsc. Needs node and npm (scripts/setup.sh
# --test installs them) and, on its first run, the npm registry; skipped otherwise, saying
# why. The packages are cached in the build tree, so reruns are offline.
icedem_cli_test(clients.typescript_types 900 clients/test_typescript_client.py
                "${CMAKE_BINARY_DIR}/typescript-client")
# The served OpenAPI document against an independent OpenAPI 3.0 validator
# (openapi-spec-validator, pip); skipped, saying why, where python3 lacks it.
icedem_cli_test(clients.openapi_spec_valid 120 clients/test_openapi_spec.py)
set_tests_properties(clients.typescript_types clients.openapi_spec_valid
                     PROPERTIES SKIP_RETURN_CODE 77)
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
icedem_cli_test(cli.tokens 120 cli/token_test.py)
# Crash, hang and starvation cases of hostile clients against a real `icedem serve` (each then
# checks that the process is up and health answers within 1 s), and a damaged store
# refused at start; under a minute.
icedem_cli_test(cli.hostile_clients 600 cli/hostile_test.py)
# Cost limits and poison jobs on the real executable.
icedem_cli_test(cli.cost_limits_and_poison_jobs 180 cli/poison_limits_test.py)
# The README's curl lines against a real `icedem serve`: they follow the job their POST made.
icedem_cli_test(cli.readme_curl_lines 120 cli/readme_curl_test.py "${PROJECT_SOURCE_DIR}/README.md")
# `icedem study`: a local sweep's table equals its runs, whatever the thread count.
icedem_cli_test(cli.study_local 300 cli/study_test.py)
# `icedem serve --db :memory:` (no file written, a job's summary as on a file store) and
# the server id in the probes and /metrics.
icedem_cli_test(cli.memory_store 120 cli/memory_store_test.py)
# docs/integration.md's CI script, run from the document (icedem serve --db :memory:,
# ready, a small job, its summary against a stored one).
icedem_cli_test(docs.integration_script 180 cli/integration_doc_test.py
                "${PROJECT_SOURCE_DIR}/docs/integration.md")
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
