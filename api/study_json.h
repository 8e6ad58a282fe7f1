// A study request as JSON: many scenarios described as one (a base scenario, the fields
// varied and their values, the seeds per point), validated in full and expanded into
// the jobs it stands for (docs/studies.md, "The study request").
//
//   {"name": "...", "tags": ["..."], "base": <scenario request>,
//    "axes": [{"path": "/ice/concentration", "values": [0.2, 0.5, 0.9]}, ...],
//    "combine": "grid" | "zip",
//    "points": [{"/ice/concentration": 0.2, "/ice/thickness_m": 2}, ...],
//    "seeds": 3 | [1, 2, 3], "exposure_s": 10800}
//   or {"preset": "table3", "seeds": 1, ...}
//
// `axes` (a grid, the first axis slowest, or zipped, all axes of one length) or
// `points` (explicit points, for one-factor-at-a-time designs), not both; neither
// gives one point, the base itself (a seed ensemble). Every point runs once per seed:
// the job's scenario is the base with each of the point's fields set and "seed" set.
// Every job is validated as a job would be; an error is reported where the user put
// the offending value: at the axis value (/axes/1/values/2), at the point
// (/points/3/~1ice~1thickness_m), at the seeds (/seeds/0), or in the base (/base/...).
// An axis whose path names no field is an error at /axes/K/path.
//
// Thread safety: pure functions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "api/problem.h"
#include "api/scenario_json.h"

namespace icedem::api {

namespace study_limits {
// Jobs in one study (points x seeds): a study is admitted whole, so this bounds what
// one request can put on the queue (the queue's own limit applies too).
inline constexpr std::size_t kMaxJobs = 1'000;
inline constexpr std::size_t kMaxAxes = 8;
inline constexpr std::size_t kMaxSeeds = 1'000;
inline constexpr std::size_t kMaxTags = 32;
inline constexpr std::size_t kMaxTagBytes = 64;
inline constexpr std::size_t kMaxNameBytes = 200;
// Validating a study parses one scenario per job: the base's size times the jobs is
// bounded (a base with 100,000 explicit floes cannot be swept a thousand times).
inline constexpr std::size_t kMaxExpandedBytes = 256u << 20;
// The default exposure of the statistics when the request names none, s: three hours,
// the duration of a design storm in offshore practice.
inline constexpr double kDefaultExposureS = 10'800.0;
}  // namespace study_limits

struct StudyJobSpec {
  std::size_t point = 0;  // index into ParsedStudy::points
  std::uint64_t seed = 0;
  nlohmann::json resolved;  // the job's resolved scenario
  Scenario scenario;        // the same, parsed (for the cost check)
};

struct ParsedStudy {
  std::string name;
  std::vector<std::string> tags;
  std::vector<std::string> fields;     // the varied JSON Pointers, in first-seen order
  std::vector<nlohmann::json> points;  // each {pointer: value}, in order
  std::vector<std::uint64_t> seeds;    // every point runs with each
  double exposure_s = study_limits::kDefaultExposureS;
  std::vector<StudyJobSpec> jobs;  // point-major: point 0 with every seed, then 1, ...
  nlohmann::json resolved;         // what is stored and served: name, tags, base, fields, points,
                                   // seeds, exposure_s (and preset, axes, combine as asked)
  std::vector<FieldError> errors;  // empty when valid
  bool syntax_error = false;       // the body is not JSON this service accepts
  nlohmann::json request;          // parse_study_body: the body as parsed
  bool ok() const { return errors.empty() && !syntax_error; }
};

ParsedStudy parse_study(const nlohmann::json& request);
// Checks the bytes as for a scenario body, then parse_study. Never throws.
ParsedStudy parse_study_body(std::string_view body);

// 400 malformed-json for a syntax error, else 422 invalid-study listing every error.
Problem study_problem(const ParsedStudy& parsed);

// The study presets (`{"preset": NAME}`): name and one line on what it is.
struct StudyPresetInfo {
  std::string name;
  std::string description;
};
const std::vector<StudyPresetInfo>& study_preset_list();
// The preset's request (without seeds), or nullptr.
const nlohmann::json* find_study_preset(const std::string& name);

}  // namespace icedem::api
