// The study routes (docs/studies.md): POST/GET/DELETE /v1/studies..., a study's
// results (JSON or CSV) and its plot. Installed by install_api_routes.
#pragma once

#include "server/auth.h"
#include "server/http_service.h"
#include "server/job_service.h"

namespace icedem::server {

// REQUIRES: `jobs`, `auth` and `http` outlive the server's use of the routes. Tokens
// scope studies as they scope jobs: a user sees only its own (another's is 404).
void install_study_routes(HttpService& http, JobService& jobs, const Authenticator& auth);

}  // namespace icedem::server
