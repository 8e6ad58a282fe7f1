// The OpenAPI component schemas of the scenario, generated from the field table
// (api/scenario_fields.h) when the document is first asked for: nothing about a field
// (name, kind, unit, range, enum values, default, description) is written here.
//
// Two families, distinct on purpose:
//   ScenarioRequest   what POST /v1/jobs takes: only `type` (and the fields of array
//                     elements the table marks required) must be given; every other
//                     field is optional and carries its `default` where that is the same
//                     for every scenario type sharing the schema, or names the default
//                     per type in its description.
//   Scenario          the resolved scenario of a job and of GET /v1/presets/{name}:
//                     every field the resolved document always holds is required.
// Each is a oneOf over the types discriminated by `type` (MooredScenario[Request],
// ...), with one schema per object (Output[Request], Mooring[Request], ...). An object
// whose fields differ between the types that use it gets one schema per type
// (MooredIce, TowedIce, ImpactIce). The names without "Request" are the ones the
// document has always had, so a client that used them keeps them.
//
// Thread safety: pure function.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/scenario.h"

namespace icedem::server {

// The schemas to merge into components.schemas (Scenario, ScenarioRequest, the
// per-type and per-object schemas, and Seed, Point and Polygon).
nlohmann::json scenario_component_schemas();

// The component name of the schema of the object at JSON Pointer `object` ("" for the
// scenario itself, "/mooring/lines/*" for a line) as a scenario of `type` sees it.
std::string scenario_schema_name(const std::string& object, ScenarioType type, bool request);

}  // namespace icedem::server
