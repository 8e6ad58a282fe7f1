// The field table's rules in words, for the documents generated from it (the OpenAPI
// descriptions of server/openapi_scenario.cc and the parameter table of docs/api.md):
// one wording in both.
//
// Thread safety: pure functions.
#pragma once

#include <string>

#include "api/scenario_fields.h"

namespace icedem::api {

// A default's number: the shortest text that reads back as v, exponents without "+" or
// leading zeros: 1e-06 -> "1e-6", 28000000 -> "2.8e7", 1025 -> "1025", 0.05 -> "0.05".
std::string number_text(double v);

// A range in the validator's words without its "must be " (describe_bounds): "> 0",
// "in [0, 1)"; "" when the range is every finite number.
std::string range_text(const Bounds& bounds);

// A field's cross-field rule ("must exceed `water_depth_m` (the line must reach the
// seabed)", "must be >= `min_size_m`"), or "" when it has none.
std::string compare_text(const FieldDef& field);

// The field that says the scenario's type (scenario_type_field()): the discriminator of
// a request, required, with no default.
bool is_type_field(const FieldDef& field);

// The names of the types in a mask, in the table's order: "moored, towed".
std::string types_text(TypeMask types);

}  // namespace icedem::api
