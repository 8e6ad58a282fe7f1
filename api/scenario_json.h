// The scenario as JSON: validation with JSON Pointer paths, resolution of defaults,
// and the resolved document. The one code path both `icedem run` and POST /v1/jobs use.
//
// Resolution: the preset the request names (or its type's reference preset, see
// api/presets.h), with the request merged over it (objects field by field, arrays and
// scalars replaced; choosing one of two alternatives — floater.diameter_m or
// floater.polygon_m, mooring.lines or mooring.catenary — drops the other). Then every
// field is validated; all errors are collected, each with its path, and unknown
// fields are errors.
//
// Thread safety: pure functions.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/problem.h"
#include "core/scenario.h"

namespace icedem::api {

struct ParsedScenario {
  Scenario scenario;
  nlohmann::json resolved;         // every default filled in (scenario.json, job "scenario")
  std::vector<FieldError> errors;  // empty when valid
  bool ok() const { return errors.empty(); }
};

ParsedScenario parse_scenario(const nlohmann::json& request);
// Parses JSON text; a syntax error is reported as one FieldError at path "".
ParsedScenario parse_scenario_text(const std::string& text);

// The resolved document of a valid scenario (parse_scenario(to_json(s)) gives s back).
nlohmann::json scenario_to_json(const Scenario& scenario);

// The problem+json answer for a request that failed validation (422, every error listed).
Problem invalid_scenario_problem(const std::vector<FieldError>& errors);

const char* scenario_type_name(ScenarioType type);

}  // namespace icedem::api
