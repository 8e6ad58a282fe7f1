// The parameter table of docs/api.md ("The scenario"), generated from the field table
// (api/scenario_fields.h): one row per object, each field with its unit, valid values
// and default (per type where the types differ). `icedem_scenario_table` (api/tools)
// writes it into docs/api.md between the two marker lines, and the test
// docs.api_scenario_table fails when the file holds anything else there.
//
// Thread safety: pure functions.
#pragma once

#include <optional>
#include <string>

namespace icedem::api {

// The Markdown table, header included, each line ending in "\n".
std::string scenario_fields_markdown();

// The lines that enclose the generated table in a document.
inline constexpr const char* kScenarioTableBegin =
    "<!-- scenario table: generated from api/scenario_fields.cc by icedem_scenario_table; "
    "do not edit by hand -->";
inline constexpr const char* kScenarioTableEnd = "<!-- end of the scenario table -->";

// `document` with the text between the marker lines replaced by `table`; nothing when
// the document lacks either marker line.
std::optional<std::string> with_scenario_table(const std::string& document,
                                               const std::string& table);

}  // namespace icedem::api
