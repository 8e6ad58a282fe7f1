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

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "api/problem.h"
#include "core/scenario.h"

namespace icedem::api {

// The limits of a scenario request: every array a client sends is bounded, and every
// polygon checked, before a job is accepted (docs/scenarios.md, "Polygon rules").
namespace limits {
// numerics.threads: far above any machine's cores this service runs on; a count beyond
// the caller's cap is simply capped (icedem run --threads, serve --threads-per-job).
inline constexpr int kMaxThreads = 256;
// Explicit floes (ice.floes_m). A generated floe has 4..~15 vertices; 64 draws a
// circle-like floe finely, and keeps a floe-floe contact (clipped on stack buffers of
// the two counts together) far below the engine's kMaxPolygonVertices per body.
inline constexpr std::size_t kMaxFloes = 100'000;
inline constexpr std::size_t kMinFloeVertices = 3;
inline constexpr std::size_t kMaxFloeVertices = 64;
// Over all explicit floes: 5 a floe at the largest count (a Voronoi floe averages 6).
inline constexpr std::size_t kMaxTotalFloeVertices = 500'000;
// floater.polygon_m: as many as floater.vertices allows for the circle (the engine's
// kMaxPolygonVertices).
inline constexpr std::size_t kMinFloaterVertices = 3;
inline constexpr std::size_t kMaxFloaterVertices = 128;
// Every polygon coordinate, m: |x|, |y| at most this (10,000 km; keeps squares and
// cross products of coordinates far from overflow and leaves 1e-9 m of resolution).
inline constexpr double kMaxCoordinateM = 1e7;
// A polygon is degenerate when two consecutive vertices (the last and the first
// included) lie closer than this fraction of its extent (the larger side of its
// bounding box), or its area is below this fraction of the extent squared (a
// rectangle thinner than 1/1000 of its length).
inline constexpr double kMinVertexSpacingRatio = 1e-6;
inline constexpr double kMinAreaRatio = 1e-3;
// Overlap search among the floes: at most this many box pairs sharing a grid cell per
// floe (regular fields need under 10; a field of very unequal floes that needs more is
// refused rather than checked in quadratic time).
inline constexpr std::size_t kMaxOverlapCandidatesPerFloe = 64;
// mooring.lines, each line's curve, tow.speed_schedule.
inline constexpr std::size_t kMaxMooringLines = 64;
inline constexpr std::size_t kMaxCurvePoints = 1'000;
inline constexpr std::size_t kMaxSpeedSchedulePoints = 1'000;
// Errors listed in one answer; past it, one entry at path "" says how many more.
inline constexpr std::size_t kMaxReportedErrors = 100;
// Request bodies: nesting depth of arrays and objects (a scenario needs 6).
inline constexpr std::size_t kMaxJsonDepth = 64;
// output.interval_s, s: the shortest sampling interval taken. The series has a row
// every interval (interpolated between steps), so a tiny interval is a huge series;
// values far below any step a run could take (1e-20, 5e-324) are refused as mistakes
// (the smallest automatic step, a 5 cm floe at the default modulus, is about
// 1.6e-4 s), and the service's series limit refuses what is merely long.
inline constexpr double kMinOutputIntervalS = 1e-6;
}  // namespace limits

struct ParsedScenario {
  Scenario scenario;
  nlohmann::json resolved;         // every default filled in (scenario.json, job "scenario")
  std::vector<FieldError> errors;  // empty when valid (at most kMaxReportedErrors + 1)
  // parse_scenario_body / parse_scenario_text only: the text is not JSON this service
  // accepts (invalid UTF-8, a syntax error, a number that overflows a double, an
  // integer literal beyond 64 bits, nesting deeper than kMaxJsonDepth). `errors` then
  // holds one entry at path "" saying what and where, in our words.
  bool syntax_error = false;
  std::size_t syntax_error_offset = 0;  // byte offset into the text of the fault
  nlohmann::json request;               // parse_scenario_body: the body as parsed
  bool ok() const { return errors.empty(); }
};

ParsedScenario parse_scenario(const nlohmann::json& request);

// The bytes of a request body, checked (UTF-8, syntax, numbers, depth) and parsed: the
// checks are the same for every body the service reads (a scenario, a study). On a
// fault, `message` says what and where in our words ("malformed JSON: ..."); an empty
// body is told to send a `what` object ("scenario", "study").
struct JsonBody {
  nlohmann::json document;  // the body as parsed (when !syntax_error)
  bool syntax_error = false;
  std::size_t syntax_error_offset = 0;  // byte offset into the body of the fault
  std::string message;
};
JsonBody read_json_body(std::string_view body, std::string_view what);

// The one entry point for request bodies (POST /v1/jobs, `icedem run`): checks the
// bytes (UTF-8, syntax, numbers, depth) and, when they are JSON, does what
// parse_scenario does. Never throws; never quotes a library's message.
ParsedScenario parse_scenario_body(std::string_view body);
// The same (kept for callers that hold a std::string).
ParsedScenario parse_scenario_text(const std::string& text);

// The answer for a body that failed: 400 malformed-json (detail: what and the byte
// offset) for a syntax error, else 422 invalid-scenario (invalid_scenario_problem).
Problem scenario_problem(const ParsedScenario& parsed);

// The resolved document of a valid scenario (parse_scenario(to_json(s)) gives s back).
nlohmann::json scenario_to_json(const Scenario& scenario);

// The problem+json answer for a request that failed validation (422, every error listed).
Problem invalid_scenario_problem(const std::vector<FieldError>& errors);

const char* scenario_type_name(ScenarioType type);

}  // namespace icedem::api
