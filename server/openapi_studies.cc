// The study routes of server/study_routes.cc and the study request of api/study_json.h
// written down (docs/studies.md is the prose companion). Change them together.
#include "server/openapi_studies.h"

#include <string>

#include "api/study_json.h"
#include "api/study_results.h"

namespace icedem::server {

namespace {

const char* const kPaths = R"JSON({
  "/v1/studies": {
    "post": {
      "tags": ["studies"],
      "operationId": "submitStudy",
      "summary": "Submit a study: a sweep of points, each run with several seeds",
      "description": "Validates every job the study stands for as a job would be (errors at the axis value, point, seed or base field where the offending value was written), checks each against the cost limits, and stores the study and all its jobs in one transaction; its jobs are ordinary jobs on the same queue. A study that does not fit the queue or the submitter's quota whole is refused whole.",
      "parameters": [{"$ref": "#/components/parameters/IdempotencyKey"}],
      "requestBody": {
        "required": true,
        "content": {"application/json": {
          "schema": {"$ref": "#/components/schemas/StudyRequest"},
          "examples": {
            "sweep": {"summary": "Concentration x thickness, 3 seeds each",
                      "value": {"name": "c-h sweep", "base": {"type": "moored", "duration_s": 600},
                                "axes": [{"path": "/ice/concentration", "values": [0.2, 0.5, 0.9]},
                                         {"path": "/ice/thickness_m", "values": [1, 2]}],
                                "seeds": 3}},
            "table3": {"summary": "The case study's sweep, one seed per point", "value": {"preset": "table3", "seeds": 1}},
            "ensemble": {"summary": "Ten seeds of one condition", "value": {"preset": "kulluk_seeds", "seeds": 10}}
          }}}
      },
      "responses": {
        "201": {"description": "Stored (or, with an Idempotency-Key already used for the same request, the earlier study, with `Idempotent-Replayed: true`).",
                "headers": {"Location": {"$ref": "#/components/headers/Location"},
                            "Idempotent-Replayed": {"$ref": "#/components/headers/IdempotentReplayed"}},
                "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Study"}}}},
        "400": {"description": "`malformed-json`: the body is not JSON this service takes.",
                "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}},
        "413": {"$ref": "#/components/responses/PayloadTooLarge"},
        "415": {"description": "`unsupported-media-type`: the body is not sent as JSON.",
                "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}},
        "422": {"description": "`invalid-study`: the study or one of its jobs breaks a rule (`errors` lists each at its JSON Pointer into the study request); `too-costly`: a job is over the cost limits (the detail names its point and seed); `idempotency-key-reused`.",
                "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"},
                  "example": {"type": "/problems/invalid-study", "title": "Invalid study", "status": 422,
                              "detail": "the study has 2 errors: /axes/1/path names no field of this scenario (/ice/colour: unknown field), ...",
                              "errors": [{"path": "/axes/1/path", "message": "names no field of this scenario (/ice/colour: unknown field)"},
                                         {"path": "/axes/0/values/1", "message": "must be in [0, 1)"}]}}}},
        "429": {"description": "`quota-exceeded`: the study's jobs would take the token past its `max_queued`.",
                "headers": {"Retry-After": {"$ref": "#/components/headers/RetryAfter"}},
                "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}},
        "500": {"$ref": "#/components/responses/InternalError"},
        "503": {"description": "`queue-full`: the study's jobs do not fit the queue (`--max-queue`), or `unavailable`: the store is busy.",
                "headers": {"Retry-After": {"$ref": "#/components/headers/RetryAfter"}},
                "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}}
      }
    },
    "get": {
      "tags": ["studies"],
      "operationId": "listStudies",
      "summary": "List studies, newest first, a page at a time",
      "parameters": [
        {"name": "limit", "in": "query", "required": false, "description": "Studies per page.",
         "schema": {"type": "integer", "minimum": 1, "maximum": 1000, "default": 20}},
        {"name": "cursor", "in": "query", "required": false, "description": "An opaque page cursor from the `next` link.",
         "schema": {"type": "string"}}
      ],
      "responses": {
        "200": {"description": "A page of studies (without `definition`).",
                "content": {"application/json": {"schema": {"$ref": "#/components/schemas/StudyList"}}}},
        "400": {"$ref": "#/components/responses/InvalidQuery"},
        "500": {"$ref": "#/components/responses/InternalError"},
        "503": {"$ref": "#/components/responses/Unavailable"}
      }
    }
  },
  "/v1/studies/{id}": {
    "parameters": [{"$ref": "#/components/parameters/StudyId"}],
    "get": {
      "tags": ["studies"],
      "operationId": "getStudy",
      "summary": "A study: status, counts of its jobs per status, progress, ETA",
      "responses": {
        "200": {"description": "The study.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Study"}}}},
        "404": {"$ref": "#/components/responses/NotFound"},
        "500": {"$ref": "#/components/responses/InternalError"}
      }
    },
    "delete": {
      "tags": ["studies"],
      "operationId": "dismissStudy",
      "summary": "Dismiss a study's accepted and running jobs",
      "description": "Its finished jobs and their results stay; running simulations stop within a few hundred steps.",
      "responses": {
        "200": {"description": "The study after the change.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Study"}}}},
        "404": {"$ref": "#/components/responses/NotFound"},
        "500": {"$ref": "#/components/responses/InternalError"}
      }
    }
  },
  "/v1/studies/{id}/results": {
    "parameters": [{"$ref": "#/components/parameters/StudyId"}],
    "get": {
      "tags": ["studies"],
      "operationId": "getStudyResults",
      "summary": "The results table: per point, each channel's run maxima over the seeds and their statistics",
      "description": "Available at any time: jobs not (yet) successful leave null maxima, and the statistics are over the successful ones. `?format=csv` (or `Accept: text/csv`) gives one row per point with flattened column names (`ice_load_n.mean`, `ice_load_n.seed_3`, ...). docs/studies.md states each statistic's formula and assumptions.",
      "parameters": [{"name": "format", "in": "query", "required": false, "schema": {"type": "string", "enum": ["json", "csv"]}}],
      "responses": {
        "200": {"description": "The table.",
                "content": {"application/json": {"schema": {"$ref": "#/components/schemas/StudyResults"}},
                            "text/csv": {"schema": {"type": "string"}}}},
        "404": {"$ref": "#/components/responses/NotFound"},
        "500": {"$ref": "#/components/responses/InternalError"}
      }
    }
  },
  "/v1/jobs/{id}/extremes": {
    "parameters": [{"$ref": "#/components/parameters/JobId"}],
    "get": {
      "tags": ["results"],
      "operationId": "getJobExtremes",
      "summary": "Block maxima of one run's series channel and their Gumbel statistics",
      "description": "The run's series is cut into whole blocks of `block_s` seconds from its start (a last partial block is dropped), the largest sample of each block is taken, and the statistics of a study's point are computed over those maxima, with N = exposure_s / block_s. Blocks of one run are independent only when a block is long against the load's correlation time (docs/studies.md); the maxima are of the series samples (`output.interval_s`), not of every step.",
      "parameters": [
        {"name": "channel", "in": "query", "required": false, "schema": {"type": "string", "default": "ice_global_n"}, "description": "A series channel."},
        {"name": "block_s", "in": "query", "required": true, "schema": {"type": "number", "exclusiveMinimum": true, "minimum": 0}, "description": "The block length, s."},
        {"name": "exposure_s", "in": "query", "required": false, "schema": {"type": "number", "default": 10800}, "description": "The exposure of the expected maximum and return level, s."}
      ],
      "responses": {
        "200": {"description": "The block maxima and their statistics.",
                "content": {"application/json": {"schema": {"$ref": "#/components/schemas/BlockExtremes"}}}},
        "400": {"$ref": "#/components/responses/InvalidQuery"},
        "404": {"$ref": "#/components/responses/NotFound"},
        "500": {"$ref": "#/components/responses/InternalError"}
      }
    }
  },
  "/v1/studies/{id}/plot.svg": {
    "parameters": [{"$ref": "#/components/parameters/StudyId"}],
    "get": {
      "tags": ["studies"],
      "operationId": "getStudyPlot",
      "summary": "One channel's maxima against one varied field: each point's mean, min and max over the seeds",
      "parameters": [
        {"name": "x", "in": "query", "required": true, "description": "A varied field of the study (its JSON Pointer, e.g. /ice/concentration).", "schema": {"type": "string"}},
        {"name": "y", "in": "query", "required": false, "description": "A channel of the results.", "schema": {"type": "string", "default": "ice_load_n"}}
      ],
      "responses": {
        "200": {"description": "The plot.", "content": {"image/svg+xml": {"schema": {"type": "string"}}}},
        "400": {"$ref": "#/components/responses/InvalidQuery"},
        "404": {"$ref": "#/components/responses/NotFound"},
        "500": {"$ref": "#/components/responses/InternalError"}
      }
    }
  }
})JSON";

const char* const kSchemas = R"JSON({
  "StudyRequest": {
    "type": "object",
    "additionalProperties": false,
    "description": "A study: a base scenario, the fields varied (axes combined as a grid, the first axis slowest, or zipped; or explicit points) and the seeds each point runs with. Neither axes nor points: one point, the base (a seed ensemble). A study preset gives the rest; the request's keys replace the preset's, and its `base` is merged over the preset's base.",
    "properties": {
      "preset": {"type": "string", "description": "A study preset.", "enum": []},
      "name": {"type": "string", "maxLength": 200, "pattern": "^[^\\u0000-\\u001f\\u007f]*$", "description": "A name for people; the study's jobs carry it. No control characters."},
      "tags": {"type": "array", "maxItems": 32, "uniqueItems": true, "items": {"type": "string", "minLength": 1, "maxLength": 64, "pattern": "^[^\\u0000-\\u001f\\u007f]*$"},
               "description": "Labels; the study's jobs carry them (GET /v1/jobs?tag=)."},
      "base": {"$ref": "#/components/schemas/ScenarioRequest"},
      "axes": {"type": "array", "minItems": 1, "maxItems": 8,
               "items": {"type": "object", "additionalProperties": false, "required": ["path", "values"],
                         "properties": {"path": {"type": "string", "description": "A JSON Pointer to a scenario field (not /type, /preset or /seed).", "example": "/ice/concentration"},
                                        "values": {"type": "array", "minItems": 1, "items": {}, "description": "The field's values, each valid for the field."}}}},
      "combine": {"type": "string", "enum": ["grid", "zip"], "default": "grid"},
      "points": {"type": "array", "minItems": 1, "maxItems": 1000,
                 "items": {"type": "object", "minProperties": 1, "additionalProperties": {},
                           "description": "{JSON Pointer: value, ...}"}},
      "seeds": {"oneOf": [{"type": "integer", "minimum": 1, "maximum": 1000, "description": "A count: seeds 1 to n."},
                          {"type": "array", "minItems": 1, "maxItems": 1000, "uniqueItems": true, "items": {"type": "integer", "minimum": 0}}],
                "description": "The seeds every point runs with; absent, the base's own seed, once."},
      "exposure_s": {"type": "number", "exclusiveMinimum": true, "minimum": 0, "maximum": 1e10, "default": 10800,
                     "description": "The exposure of the expected maximum and the return level, s (default three hours)."}
    }
  },
  "Study": {
    "type": "object",
    "required": ["id", "status", "counts", "jobs", "progress", "eta_s", "created", "links"],
    "properties": {
      "id": {"type": "string", "example": "1"},
      "name": {"type": "string", "nullable": true},
      "tags": {"type": "array", "items": {"type": "string"}},
      "status": {"allOf": [{"$ref": "#/components/schemas/JobStatus"}],
                 "description": "From its jobs': successful when all are; failed when all finished and one failed; dismissed when all finished otherwise; running once one started; accepted before."},
      "counts": {"type": "object", "description": "Jobs per status.",
                 "properties": {"accepted": {"type": "integer"}, "running": {"type": "integer"}, "successful": {"type": "integer"},
                                "failed": {"type": "integer"}, "dismissed": {"type": "integer"}}},
      "jobs": {"type": "integer", "minimum": 1, "description": "How many jobs the study has."},
      "progress": {"type": "number", "minimum": 0, "maximum": 1},
      "eta_s": {"type": "number", "nullable": true, "description": "Seconds until every job is done, from the finished runs' mean time, the jobs left and the workers; null before any run can tell."},
      "created": {"type": "string", "format": "date-time"},
      "owner": {"type": "string", "nullable": true},
      "definition": {"type": "object", "description": "The study as resolved: name, tags, base, fields (the varied pointers), points, seeds, exposure_s (and preset, axes, combine as asked). Absent in lists."},
      "links": {"type": "array", "items": {"$ref": "#/components/schemas/Link"},
                "description": "self, jobs, results, results-csv, and plot when fields are varied."}
    }
  },
  "BlockExtremes": {
    "type": "object",
    "required": ["job", "channel", "block_s", "blocks", "maxima", "exposure_s", "exposure_over_block", "stats"],
    "properties": {
      "job": {"type": "string"}, "channel": {"type": "string"},
      "block_s": {"type": "number"}, "blocks": {"type": "integer"},
      "maxima": {"type": "array", "items": {"type": "number"}, "description": "The largest sample of each whole block, in order."},
      "exposure_s": {"type": "number"}, "exposure_over_block": {"type": "number"},
      "stats": {"$ref": "#/components/schemas/ChannelStats"}
    }
  },
  "StudyList": {
    "type": "object",
    "required": ["studies", "links"],
    "properties": {
      "studies": {"type": "array", "items": {"$ref": "#/components/schemas/Study"}},
      "links": {"type": "array", "items": {"$ref": "#/components/schemas/Link"}}
    }
  },
  "ChannelStats": {
    "type": "object",
    "description": "One channel's run maxima at one point, over its successful seeds (docs/studies.md). Null where the figure needs more (two distinct maxima for the fit, an exposure longer than one run for the return level).",
    "properties": {
      "count": {"type": "integer"},
      "mean": {"type": "number", "nullable": true}, "std": {"type": "number", "nullable": true, "description": "The sample standard deviation (n - 1)."},
      "min": {"type": "number", "nullable": true}, "max": {"type": "number", "nullable": true},
      "gumbel_location": {"type": "number", "nullable": true, "description": "mu of the maximum-likelihood Gumbel fit."},
      "gumbel_scale": {"type": "number", "nullable": true, "description": "beta of the fit."},
      "gumbel_location_se": {"type": "number", "nullable": true}, "gumbel_scale_se": {"type": "number", "nullable": true},
      "gumbel_location_ci": {"type": "array", "nullable": true, "items": {"type": "number"}, "minItems": 2, "maxItems": 2, "description": "95% profile-likelihood interval."},
      "gumbel_scale_ci": {"type": "array", "nullable": true, "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
      "expected_max": {"type": "number", "nullable": true, "description": "The expected maximum over the exposure: mu + beta (ln N + gamma), N = exposure_s / duration_s."},
      "return_level": {"type": "number", "nullable": true, "description": "The level one run exceeds with probability 1/N: exceeded once on average in the exposure."},
      "return_level_ci": {"type": "array", "nullable": true, "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
      "anderson_darling": {"type": "number", "nullable": true, "description": "A^2 of the maxima against the fit."},
      "anderson_darling_5pct": {"type": "number", "nullable": true, "description": "Its 5% critical value for this many maxima."}
    }
  },
  "StudyResults": {
    "type": "object",
    "required": ["study", "fields", "seeds", "exposure_s", "confidence", "channels", "rows"],
    "properties": {
      "study": {"type": "string"},
      "fields": {"type": "array", "items": {"type": "string"}},
      "seeds": {"type": "array", "items": {"type": "integer"}},
      "exposure_s": {"type": "number"},
      "confidence": {"type": "number", "description": "Of the intervals (0.95)."},
      "channels": {"type": "array", "items": {"type": "string"}, "description": "ice_load_n, mooring_load_n, offset_m, tow_load_n: those the jobs report."},
      "rows": {"type": "array", "items": {
        "type": "object",
        "required": ["point", "jobs", "maxima", "stats"],
        "properties": {
          "point": {"type": "object", "description": "{JSON Pointer: value} of this point."},
          "jobs": {"type": "array", "items": {"type": "string"}},
          "status": {"type": "object", "description": "Its jobs per status."},
          "exposure_over_run": {"type": "number", "nullable": true, "description": "N = exposure_s / duration_s."},
          "maxima": {"type": "object", "additionalProperties": {"type": "array", "items": {"type": "number", "nullable": true}},
                     "description": "Per channel, one maximum per seed (in the order of `seeds`): the job summary's maximum; null for a job without results."},
          "stats": {"type": "object", "additionalProperties": {"$ref": "#/components/schemas/ChannelStats"}}
        }}}
    }
  }
})JSON";

}  // namespace

const nlohmann::json& study_openapi_paths() {
  static const nlohmann::json paths = nlohmann::json::parse(kPaths);
  return paths;
}

const nlohmann::json& study_openapi_schemas() {
  static const nlohmann::json schemas = [] {
    nlohmann::json s = nlohmann::json::parse(kSchemas);
    auto& names = s["StudyRequest"]["properties"]["preset"]["enum"];
    for (const api::StudyPresetInfo& p : api::study_preset_list()) names.push_back(p.name);
    s["StudyRequest"]["properties"]["exposure_s"]["default"] = api::study_limits::kDefaultExposureS;
    return s;
  }();
  return schemas;
}

}  // namespace icedem::server
