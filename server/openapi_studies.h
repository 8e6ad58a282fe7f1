// The study part of the OpenAPI document (server/openapi.cc merges it): the paths
// under /v1/studies and their component schemas. Thread safety: immutable data.
#pragma once

#include <nlohmann/json.hpp>

namespace icedem::server {

const nlohmann::json& study_openapi_paths();
const nlohmann::json& study_openapi_schemas();

}  // namespace icedem::server
