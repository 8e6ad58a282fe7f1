// The OpenAPI 3 document of the service, served at GET /v1/openapi.json.
//
// The document is the behaviour of server/api_routes.cc and server/job_service.cc written
// down: every route, parameter, header, status code and problem slug. Change it together
// with them (docs/api.md is the prose companion).
//
// The scenario's schemas are generated from the field table (server/openapi_scenario.h):
// ScenarioRequest for what a request may send, Scenario for the resolved document. The
// rest is data, server/openapi/*.json, embedded at build time (server/openapi_files.h):
// document.json (info, servers, tags, the paths of the service and the job queue),
// result_paths.json (a job's results, the presets, this document, the metrics),
// components.json (parameters, headers, the problem responses, the schemas of jobs and
// results) and the study paths and schemas (server/openapi_studies.h). What is written
// here is what the code knows and the files cannot: the version, the preset names, and
// which routes need a token or read the store. openapi_document() assembles it once.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>

#include "api/presets.h"
#include "icedem/version.h"
#include "server/api_routes.h"
#include "server/openapi_files.h"
#include "server/openapi_scenario.h"
#include "server/openapi_studies.h"

namespace icedem::server {

namespace {

// Bearer tokens (server/auth.h, docs/api.md "Authentication and ownership"): with
// `icedem serve --tokens`, the job and study routes and /metrics need one (the scheme is
// components.securitySchemes.bearer; the 403 and 429 answers are in the routes' files).
void add_bearer_tokens(nlohmann::json& j) {
  using nlohmann::json;
  const json unauthorized = {
      {"description", "`unauthorized`: no token, or not a valid one (tokens on)."},
      {"headers",
       {{"WWW-Authenticate",
         {{"schema", {{"type", "string"}}}, {"example", "Bearer realm=\"icedem\""}}}}},
      {"content",
       {{"application/problem+json", {{"schema", {{"$ref", "#/components/schemas/Problem"}}}}}}}};
  for (auto& [path, item] : j["paths"].items()) {
    if (path.rfind("/v1/jobs", 0) != 0 && path.rfind("/v1/studies", 0) != 0 && path != "/metrics") {
      continue;
    }
    for (auto& [method, op] : item.items()) {
      if (!op.is_object() || !op.contains("responses")) continue;
      op["security"] = json::array({{{"bearer", json::array()}}, json::object()});
      op["responses"]["401"] = unauthorized;
    }
  }
  // Every job route reads the store: a store that cannot answer is 503 (`unavailable`).
  for (auto& [path, item] : j["paths"].items()) {
    if (path.rfind("/v1/jobs", 0) != 0) continue;
    for (auto& [method, op] : item.items()) {
      if (!op.is_object() || !op.contains("responses") || op["responses"].contains("503")) {
        continue;
      }
      op["responses"]["503"] = {{"$ref", "#/components/responses/Unavailable"}};
    }
  }
}

}  // namespace

nlohmann::json openapi_file(std::string_view name) {
  for (const EmbeddedFile& f : embedded_openapi_files()) {
    if (f.name == name) return nlohmann::json::parse(f.text);
  }
  throw std::logic_error("server/openapi/" + std::string(name) + " is not embedded");
}

const std::string& openapi_document() {
  static const std::string doc = [] {
    nlohmann::json j = openapi_file("document.json");
    j["info"]["version"] = kVersion;
    j["paths"].update(openapi_file("result_paths.json"));
    j["components"] = openapi_file("components.json");
    j["components"]["schemas"].update(scenario_component_schemas());
    j["paths"].update(study_openapi_paths());
    j["components"]["schemas"].update(study_openapi_schemas());
    auto& preset_names = j["paths"]["/v1/presets/{name}"]["parameters"][0]["schema"]["enum"];
    for (const api::PresetInfo& p : api::preset_list()) preset_names.push_back(p.name);
    add_bearer_tokens(j);
    return j.dump(2);
  }();
  return doc;
}

}  // namespace icedem::server
