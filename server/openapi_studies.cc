// The study routes of server/study_routes.cc and the study request of api/study_json.h
// written down (docs/studies.md is the prose companion): server/openapi/study_paths.json
// and study_schemas.json, with the study presets' names and the default exposure from
// the code. Change them together.
#include "server/openapi_studies.h"

#include "api/study_json.h"
#include "server/openapi_files.h"

namespace icedem::server {

const nlohmann::json& study_openapi_paths() {
  static const nlohmann::json paths = openapi_file("study_paths.json");
  return paths;
}

const nlohmann::json& study_openapi_schemas() {
  static const nlohmann::json schemas = [] {
    nlohmann::json s = openapi_file("study_schemas.json");
    auto& names = s["StudyRequest"]["properties"]["preset"]["enum"];
    for (const api::StudyPresetInfo& p : api::study_preset_list()) names.push_back(p.name);
    s["StudyRequest"]["properties"]["exposure_s"]["default"] = api::study_limits::kDefaultExposureS;
    return s;
  }();
  return schemas;
}

}  // namespace icedem::server
