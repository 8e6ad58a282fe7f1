// The OpenAPI 3 document of the service, served at GET /v1/openapi.json.
#include <nlohmann/json.hpp>

#include "icedem/version.h"
#include "server/api_routes.h"

namespace icedem::server {

namespace {
const char* const kOpenApi = R"JSON({
  "openapi": "3.0.3",
  "info": {"title": "icedem", "version": "VERSION",
           "description": "Managed sea-ice loads on moored floating platforms (2-D DEM)."},
  "paths": {}
})JSON";
}  // namespace

const std::string& openapi_document() {
  static const std::string doc = [] {
    nlohmann::json j = nlohmann::json::parse(kOpenApi);
    j["info"]["version"] = kVersion;
    return j.dump(2);
  }();
  return doc;
}

}  // namespace icedem::server
