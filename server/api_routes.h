// The job API routes of the contract (HTTP section): POST/GET/DELETE /v1/jobs...,
// summary, series (JSON or CSV, streamed), frames, OpenAPI, presets and /metrics.
// Installed on an HttpService before it binds.
#pragma once

#include "server/http_service.h"
#include "server/job_service.h"

namespace icedem::server {

// REQUIRES: `jobs` and `http` outlive the server's use of the routes.
void install_api_routes(HttpService& http, JobService& jobs);

// The OpenAPI 3 document of the service (server/openapi.cc).
const std::string& openapi_document();

}  // namespace icedem::server
