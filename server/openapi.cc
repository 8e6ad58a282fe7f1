// The OpenAPI 3 document of the service, served at GET /v1/openapi.json.
//
// The document is the behaviour of server/api_routes.cc, server/job_service.cc and
// api/scenario_json.cc written down: every route, parameter, header, status code and
// problem slug, and every scenario field with its unit and the validator's range.
// Change it together with them (docs/api.md is the prose companion).
//
// It is kept as several raw string literals, each a complete JSON document of its own
// (ISO C++ only guarantees string literals of 64 KiB, and -Wpedantic warns above it,
// also after concatenation of adjacent literals): the head with the job paths, the
// result paths, the shared components, and the scenario schemas. openapi_document()
// parses and merges them once.
#include <nlohmann/json.hpp>

#include "icedem/version.h"
#include "server/api_routes.h"

namespace icedem::server {

namespace {

// Info, servers, tags, and the paths of the service and the job queue.
const char* const kHead = R"JSON({
  "openapi": "3.0.3",
  "info": {
    "title": "icedem",
    "version": "VERSION",
    "description": "Managed sea-ice loads on moored floating platforms (2-D DEM).\n\nSubmit a scenario (POST /v1/jobs), poll the job (GET /v1/jobs/{id}) until its status is `successful`, `failed` or `dismissed`, then read the summary, the time series (JSON or CSV) and SVG frames. Units are SI and appear in the field names (see docs/units.md). Every error is an RFC 9457 `application/problem+json` document whose `type` is `/problems/<slug>`; invalid input lists every offending field in `errors` as a JSON Pointer. The prose guide is docs/api.md.",
    "license": {"name": "see the project repository"}
  },
  "servers": [
    {"url": "http://127.0.0.1:8080", "description": "`icedem serve` with its default address"}
  ],
  "tags": [
    {"name": "service", "description": "Health, presets, this document and metrics"},
    {"name": "jobs", "description": "Submitting, listing, polling and dismissing jobs"},
    {"name": "results", "description": "Summary, series and frames of a successful job"}
  ],
  "paths": {
    "/": {
      "get": {
        "tags": ["service"],
        "operationId": "getWebPage",
        "summary": "The web page",
        "description": "A self-contained HTML page (clients/web/index.html, built into the server) that submits scenarios, lists the queue and shows a job's summary, series plots and frames, through this API.",
        "responses": {
          "200": {"description": "The page.", "content": {"text/html": {"schema": {"type": "string"}}}}
        }
      }
    },
    "/v1/health": {
      "get": {
        "tags": ["service"],
        "operationId": "getHealth",
        "summary": "Liveness check",
        "responses": {
          "200": {
            "description": "The service is up.",
            "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Health"},
                        "example": {"status": "ok", "version": "0.1.0"}}}
          },
          "500": {"$ref": "#/components/responses/InternalError"},
          "503": {
            "description": "The job store cannot answer a trivial query (busy, full or failing); the cause is in the service's log.",
            "headers": {"Retry-After": {"$ref": "#/components/headers/RetryAfter"}},
            "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Health"},
                        "example": {"status": "unavailable", "version": "0.1.0",
                                    "detail": "the job store cannot answer just now; retry later"}}}
          }
        }
      }
    },
    "/v1/jobs": {
      "post": {
        "tags": ["jobs"],
        "operationId": "submitJob",
        "summary": "Submit a job",
        "description": "Validates the scenario in full, resolves it against its preset (every default filled in), checks the cost estimate and the queue, and stores the job as `accepted` before answering. Checks run in this order: body size (413, Content-Length or chunked), media type (415), JSON syntax (400 `malformed-json`), scenario (422 `invalid-scenario`), cost (422 `too-costly`), queue (503 `queue-full`), idempotency key (422 `idempotency-key-reused`, or a replay of the earlier job).",
        "parameters": [{"$ref": "#/components/parameters/IdempotencyKey"}],
        "requestBody": {
          "required": true,
          "description": "The scenario. Only `type` is required. Sent as `application/json` (any `+json` media type is accepted too); with curl pass `-H 'Content-Type: application/json'`, since `curl -d` sends form-urlencoded by default.",
          "content": {
            "application/json": {
              "schema": {"$ref": "#/components/schemas/Scenario"},
              "examples": {
                "small-moored": {
                  "summary": "A small moored job that runs in well under a second",
                  "value": {"type": "moored", "duration_s": 60,
                            "ice": {"concentration": 0.5, "field_length_m": 300, "field_width_m": 300},
                            "output": {"interval_s": 1.0, "frames": 2}}
                },
                "kulluk": {"summary": "The Kulluk reference case (3000 s, full field)", "value": {"type": "moored"}},
                "hsva": {"summary": "The HSVA towed iceberg", "value": {"type": "towed"}},
                "timco": {"summary": "The Timco wall impacts", "value": {"type": "impact"}}
              }
            }
          }
        },
        "responses": {
          "201": {
            "description": "Accepted (or, with an Idempotency-Key already used for the same request, the earlier job as it is now, with `Idempotent-Replayed: true`).",
            "headers": {
              "Location": {"$ref": "#/components/headers/Location"},
              "Idempotent-Replayed": {"$ref": "#/components/headers/IdempotentReplayed"}
            },
            "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Job"}}}
          },
          "400": {
            "description": "`malformed-json`: the body is not JSON this service takes (invalid UTF-8, a syntax error, a number overflowing a double, an integer literal beyond 64 bits, nesting deeper than 64; the detail gives the byte offset), or `bad-request`: Content-Length is not a number.",
            "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"},
              "example": {"type": "/problems/malformed-json", "title": "Malformed JSON", "status": 400,
                          "detail": "malformed JSON: the body ends before its JSON value is complete (byte offset 8)"}}}
          },
          "413": {"$ref": "#/components/responses/PayloadTooLarge"},
          "415": {
            "description": "`unsupported-media-type`: the body is not sent as JSON.",
            "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"},
              "example": {"type": "/problems/unsupported-media-type", "title": "Unsupported media type", "status": 415,
                          "detail": "send the scenario as application/json (got 'application/x-www-form-urlencoded'); with curl use -H 'Content-Type: application/json'"}}}
          },
          "422": {
            "description": "`invalid-scenario`: the scenario breaks the schema (`errors` lists every invalid field as a JSON Pointer, unknown fields included); `too-costly`: the cost estimate is above one of the service's limits (`--max-cost` floe-steps, `--max-job-memory-bytes` estimated peak memory, `--max-samples` series samples per channel), or the cost cannot be estimated; `idempotency-key-reused`: the Idempotency-Key was used before with a different request.",
            "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"},
              "examples": {
                "invalid-scenario": {"value": {"type": "/problems/invalid-scenario", "title": "Invalid scenario", "status": 422,
                  "detail": "2 fields are invalid: /ice/concentration must be in [0, 1), ...",
                  "errors": [{"path": "/ice/concentration", "message": "must be in [0, 1)"},
                             {"path": "/bogus", "message": "unknown field"}]}},
                "too-costly": {"value": {"type": "/problems/too-costly", "title": "Job too costly", "status": 422,
                  "detail": "the job's estimated cost is 2.22467e+07 floe-steps, above this service's limit of 1e+06 (reduce duration_s, the field or its concentration, or raise the floe size)"}},
                "idempotency-key-reused": {"value": {"type": "/problems/idempotency-key-reused", "title": "Idempotency key reused", "status": 422,
                  "detail": "the idempotency key 'abc-1' was already used with another request (job 3)"}}
              }}}
          },
          "500": {"$ref": "#/components/responses/InternalError"},
          "503": {
            "description": "`queue-full`: the queue already holds `--max-queue` accepted jobs (retry after the Retry-After seconds), or `unavailable`: the job store is busy.",
            "headers": {"Retry-After": {"$ref": "#/components/headers/RetryAfter"}},
            "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"},
              "example": {"type": "/problems/queue-full", "title": "Queue full", "status": 503,
                          "detail": "the queue holds 1000 jobs; try again later"}}}
          }
        }
      },
      "get": {
        "tags": ["jobs"],
        "operationId": "listJobs",
        "summary": "List jobs, newest first, a page at a time",
        "description": "Jobs in the list carry no `scenario` (fetch the job for it). Follow the link with `rel` `next` for the following page; the last page has none.",
        "parameters": [
          {"name": "status", "in": "query", "required": false, "description": "Only jobs with this status.",
           "schema": {"$ref": "#/components/schemas/JobStatus"}},
          {"name": "owner", "in": "query", "required": false,
           "description": "Only jobs submitted with the token of this name (tokens on). A user token lists only its own jobs anyway and may name only itself (another name is 403 `forbidden`); an admin token lists everyone's without it, and with it empty the jobs submitted without tokens.",
           "schema": {"type": "string", "maxLength": 64, "pattern": "^[A-Za-z0-9._@-]*$"}},
          {"name": "limit", "in": "query", "required": false, "description": "Jobs per page.",
           "schema": {"type": "integer", "minimum": 1, "maximum": 1000, "default": 20}},
          {"name": "cursor", "in": "query", "required": false,
           "description": "An opaque page cursor, as found in the `next` link's href. Cursors are not made by clients.",
           "schema": {"type": "string"}}
        ],
        "responses": {
          "200": {
            "description": "A page of jobs.",
            "content": {"application/json": {"schema": {"$ref": "#/components/schemas/JobList"}}}
          },
          "400": {"$ref": "#/components/responses/InvalidQuery"},
          "500": {"$ref": "#/components/responses/InternalError"},
          "503": {"$ref": "#/components/responses/Unavailable"}
        }
      }
    },
    "/v1/jobs/{id}": {
      "parameters": [{"$ref": "#/components/parameters/JobId"}],
      "get": {
        "tags": ["jobs"],
        "operationId": "getJob",
        "summary": "A job: status, progress, the resolved scenario, links to its results",
        "responses": {
          "200": {"description": "The job.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Job"}}}},
          "404": {"$ref": "#/components/responses/NotFound"},
          "500": {"$ref": "#/components/responses/InternalError"}
        }
      },
      "delete": {
        "tags": ["jobs"],
        "operationId": "dismissJob",
        "summary": "Cancel an accepted or running job",
        "description": "The job becomes `dismissed` at once; a running simulation stops within a few hundred steps. A dismissed job has no results.",
        "responses": {
          "200": {"description": "The job, now `dismissed`.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Job"}}}},
          "404": {"$ref": "#/components/responses/NotFound"},
          "409": {
            "description": "`job-finished`: the job is already successful, failed or dismissed.",
            "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"},
              "example": {"type": "/problems/job-finished", "title": "Job already finished", "status": 409,
                          "detail": "job 2 is dismissed; only accepted or running jobs can be dismissed"}}}
          },
          "500": {"$ref": "#/components/responses/InternalError"}
        }
      }
    }
  }
})JSON";

// The result paths of a job, and the service's presets, document and metrics.
const char* const kResultPaths = R"JSON({
  "/v1/jobs/{id}/summary": {
    "parameters": [{"$ref": "#/components/parameters/JobId"}],
    "get": {
      "tags": ["results"],
      "operationId": "getSummary",
      "summary": "The summary statistics of a successful job",
      "responses": {
        "200": {"description": "The summary (objects that do not apply to the job's type are absent).",
                "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Summary"}}}},
        "404": {"$ref": "#/components/responses/NoResult"},
        "500": {"$ref": "#/components/responses/InternalError"}
      }
    }
  },
  "/v1/jobs/{id}/series": {
    "parameters": [{"$ref": "#/components/parameters/JobId"}],
    "get": {
      "tags": ["results"],
      "operationId": "getSeries",
      "summary": "The time series of a successful job, as JSON columns or CSV",
      "description": "Row k at t_s = k * `output.interval_s` exactly, from t_s = 0 (the initial state) to the duration, interpolated linearly between the time steps around it (also when the step is longer than the interval). Rows are chosen by time window (`from_s`, `to_s`, on the `t_s` channel; an impact job's series has no `t_s` and ignores the window) and then decimated (`every`). CSV is chosen by `format=csv` or, without `format`, by an Accept header containing `text/csv`.",
      "parameters": [
        {"name": "channels", "in": "query", "required": false, "style": "form", "explode": false,
         "description": "Comma-separated channel names, in the order wanted (default: every channel). Moored: t_s, ice_fx_n, ice_fy_n, ice_mz_nm, ice_global_n, mooring_fx_n, mooring_fy_n, mooring_mz_nm, mooring_global_n, offset_x_m, offset_y_m, yaw_rad, and with output.line_tensions line_1_tension_n .. line_N_tension_n; towed adds tow_force_n, carriage_x_m; impact: impact, kinetic_energy_gj, peak_force_mn, impact_speed_m_s, rebound_speed_m_s, size_m, thickness_m.",
         "schema": {"type": "array", "items": {"type": "string"}}, "example": ["t_s", "ice_global_n"]},
        {"name": "from_s", "in": "query", "required": false, "description": "Start of the time window, s (inclusive; default: the first sample). Must be <= to_s.",
         "schema": {"type": "number"}},
        {"name": "to_s", "in": "query", "required": false, "description": "End of the time window, s (inclusive; default: the last sample).",
         "schema": {"type": "number"}},
        {"name": "every", "in": "query", "required": false, "description": "Keep every n-th row of the window (1 = all).",
         "schema": {"type": "integer", "minimum": 1, "maximum": 1000000, "default": 1}},
        {"name": "format", "in": "query", "required": false, "description": "`json` (columns) or `csv`. Overrides the Accept header.",
         "schema": {"type": "string", "enum": ["json", "csv"]}}
      ],
      "responses": {
        "200": {
          "description": "The series.",
          "content": {
            "application/json": {"schema": {"$ref": "#/components/schemas/Series"}},
            "text/csv": {
              "schema": {"type": "string"},
              "example": "t_s,ice_global_n\n0.11654416393335822,0\n1.048897475400224,0\n"
            }
          }
        },
        "400": {"$ref": "#/components/responses/InvalidQuery"},
        "404": {"$ref": "#/components/responses/NoResult"},
        "500": {"$ref": "#/components/responses/InternalError"}
      }
    }
  },
  "/v1/jobs/{id}/frames/{k}.svg": {
    "parameters": [
      {"$ref": "#/components/parameters/JobId"},
      {"name": "k", "in": "path", "required": true,
       "description": "Frame index, 0-based (0 is t = 0). A job has `output.frames` frames; impact jobs have none.",
       "schema": {"type": "integer", "minimum": 0}}
    ],
    "get": {
      "tags": ["results"],
      "operationId": "getFrame",
      "summary": "A snapshot of the run as SVG",
      "description": "Ice white on sea blue, structures red, mooring or towing lines amber, with a scale bar and the time.",
      "responses": {
        "200": {"description": "The frame.", "content": {"image/svg+xml": {"schema": {"type": "string"}}}},
        "404": {"$ref": "#/components/responses/NoResult"},
        "500": {"$ref": "#/components/responses/InternalError"}
      }
    }
  },
  "/v1/presets": {
    "get": {
      "tags": ["service"],
      "operationId": "listPresets",
      "summary": "The presets (reference cases) a scenario can start from",
      "responses": {
        "200": {"description": "The presets.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/PresetList"}}}}
      }
    }
  },
  "/v1/presets/{name}": {
    "parameters": [
      {"name": "name", "in": "path", "required": true, "description": "Preset name.",
       "schema": {"type": "string", "enum": ["kulluk", "hsva", "timco"]}}
    ],
    "get": {
      "tags": ["service"],
      "operationId": "getPreset",
      "summary": "A preset as a fully resolved scenario (every default filled in)",
      "description": "The body is a valid request: submitting it (changed or not) runs that case.",
      "responses": {
        "200": {"description": "The resolved scenario.", "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Scenario"}}}},
        "404": {"$ref": "#/components/responses/NotFound"}
      }
    }
  },
  "/v1/openapi.json": {
    "get": {
      "tags": ["service"],
      "operationId": "getOpenApi",
      "summary": "This document",
      "responses": {
        "200": {"description": "The OpenAPI 3.0.3 document.", "content": {"application/json": {"schema": {"type": "object"}}}}
      }
    }
  },
  "/metrics": {
    "get": {
      "tags": ["service"],
      "operationId": "getMetrics",
      "summary": "Prometheus metrics (text exposition format 0.0.4)",
      "description": "icedem_jobs{state} (gauge: jobs in the store by status), icedem_job_run_seconds (histogram of finished runs' wall time, s), icedem_job_runs_total{outcome=successful|failed|cancelled} (counter), icedem_http_requests_total{route,code} (counter; ids in routes replaced by {id}), icedem_workers (gauge: simulation threads).",
      "responses": {
        "200": {"description": "The metrics.",
                "content": {"text/plain": {"schema": {"type": "string"},
                            "example": "# HELP icedem_workers Simulation worker threads.\n# TYPE icedem_workers gauge\nicedem_workers 2\n"}}}
      }
    }
  }
})JSON";

// Parameters, headers, the problem responses, and the schemas of jobs and results.
const char* const kComponents = R"JSON({
  "parameters": {
    "JobId": {
      "name": "id", "in": "path", "required": true,
      "description": "Job id (a positive integer, as the string the job's `id` gives).",
      "schema": {"type": "string", "pattern": "^[0-9]+$"}, "example": "1"
    },
    "IdempotencyKey": {
      "name": "Idempotency-Key", "in": "header", "required": false,
      "description": "Any string naming this submission. Repeating a request with the same key and the same body (compared as parsed JSON, so formatting and key order do not matter) gives the job created the first time (201 with `Idempotent-Replayed: true`) instead of a second job; the same key with a different body is 422 `idempotency-key-reused`. Keys do not expire.",
      "schema": {"type": "string"}, "example": "sweep-2026-01-c0.5"
    }
  },
  "headers": {
    "Location": {"description": "The new job's path, /v1/jobs/{id}.", "schema": {"type": "string"}, "example": "/v1/jobs/1"},
    "IdempotentReplayed": {"description": "`true` when the answer is the job an earlier request with the same Idempotency-Key created.",
                           "schema": {"type": "string", "enum": ["true"]}},
    "RetryAfter": {"description": "Seconds to wait before trying again.", "schema": {"type": "integer"}, "example": 30}
  },
  "responses": {
    "NotFound": {
      "description": "`not-found`: no such job (or preset, or route).",
      "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"},
        "example": {"type": "/problems/not-found", "title": "Not found", "status": 404, "detail": "no job 999"}}}
    },
    "NoResult": {
      "description": "`not-found`: no such job, or no such frame; `result-not-ready`: the job is accepted or running (poll the job); `no-result`: the job failed or was dismissed and has no result.",
      "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"},
        "examples": {
          "result-not-ready": {"value": {"type": "/problems/result-not-ready", "title": "Result not ready", "status": 404, "detail": "job 7 is running (progress 42%)"}},
          "no-result": {"value": {"type": "/problems/no-result", "title": "No result", "status": 404, "detail": "job 2 is dismissed and has no result"}},
          "not-found": {"value": {"type": "/problems/not-found", "title": "Not found", "status": 404, "detail": "job 1 has 2 frames (0-based)"}}
        }}}
    },
    "InvalidQuery": {
      "description": "`invalid-query`: a query parameter is invalid; `errors` names each parameter (the path is the parameter's name).",
      "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"},
        "example": {"type": "/problems/invalid-query", "title": "Invalid query parameters", "status": 400,
                    "detail": "every must be an integer >= 1",
                    "errors": [{"path": "every", "message": "must be an integer >= 1"}]}}}
    },
    "PayloadTooLarge": {
      "description": "`payload-too-large`: the body exceeds the service's `--max-body-bytes` (default 8 MiB).",
      "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"},
        "example": {"type": "/problems/payload-too-large", "title": "Payload too large", "status": 413, "detail": "the request body exceeds 8388608 bytes"}}}
    },
    "InternalError": {
      "description": "`internal-error`: the service failed (the detail never carries internals).",
      "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}
    },
    "Unavailable": {
      "description": "`unavailable`: the job store is busy; retry.",
      "content": {"application/problem+json": {"schema": {"$ref": "#/components/schemas/Problem"}}}
    }
  },
  "schemas": {
    "Problem": {
      "type": "object",
      "description": "An RFC 9457 problem details object. Problem types (`type` = `/problems/<slug>`): bad-request 400, malformed-json 400, invalid-query 400, unauthorized 401, forbidden 403, not-found 404, result-not-ready 404, no-result 404, method-not-allowed 405 (with an `Allow` header), job-finished 409, payload-too-large 413, uri-too-long 414, unsupported-media-type 415, misdirected-request 421, request-header-fields-too-large 431, invalid-scenario 422, too-costly 422, idempotency-key-reused 422, invalid-input 422, quota-exceeded 429, internal-error 500, queue-full 503, unavailable 503, over-capacity 503. A failed job carries its failure as `problem` with type run-failed, whose status is that of the cause (422 for input the run itself found invalid, e.g. a mooring line leaving its tension curve, with the field in `errors`; 500 otherwise). Any other HTTP error is http-<code>.",
      "required": ["type", "title", "status", "detail"],
      "properties": {
        "type": {"type": "string", "description": "A relative URI reference `/problems/<slug>` naming the kind of problem.", "example": "/problems/invalid-scenario"},
        "title": {"type": "string", "description": "Short summary, the same for every problem of this type.", "example": "Invalid scenario"},
        "status": {"type": "integer", "description": "The HTTP status code.", "example": 422},
        "detail": {"type": "string", "description": "This occurrence, in words."},
        "errors": {"type": "array", "description": "Every invalid input field (present only when there are some).",
                   "items": {"$ref": "#/components/schemas/FieldError"}}
      }
    },
    "FieldError": {
      "type": "object",
      "required": ["path", "message"],
      "properties": {
        "path": {"type": "string", "description": "A JSON Pointer into the request body (\"\" for the whole body), or for query errors the parameter name.", "example": "/ice/concentration"},
        "message": {"type": "string", "description": "The rule the value broke.", "example": "must be in [0, 1)"}
      }
    },
    "Link": {
      "type": "object",
      "required": ["rel", "href"],
      "properties": {
        "rel": {"type": "string", "description": "self, next (job lists); summary, series, series-csv, frame (successful jobs)."},
        "href": {"type": "string", "description": "A path on this service.", "example": "/v1/jobs/1/summary"}
      }
    },
    "Health": {
      "type": "object",
      "required": ["status", "version"],
      "properties": {
        "status": {"type": "string", "enum": ["ok", "unavailable"]},
        "version": {"type": "string", "description": "The icedem version (with the git commit)."},
        "detail": {"type": "string", "description": "With `unavailable`: what is wrong, in words."}
      }
    },
    "JobStatus": {
      "type": "string",
      "enum": ["accepted", "running", "successful", "failed", "dismissed"],
      "description": "As in OGC API - Processes. accepted: queued; running: a worker is simulating it; successful: results available; failed: see `problem`; dismissed: cancelled by DELETE."
    },
    "Job": {
      "type": "object",
      "required": ["id", "status", "progress", "created", "started", "finished", "message", "attempts", "links"],
      "properties": {
        "id": {"type": "string", "description": "Job id (digits).", "example": "1"},
        "status": {"$ref": "#/components/schemas/JobStatus"},
        "progress": {"type": "number", "minimum": 0, "maximum": 1, "description": "Fraction of the simulated duration done (updated about every 0.5 s while running)."},
        "created": {"type": "string", "format": "date-time", "description": "UTC, ISO 8601 with milliseconds.", "example": "2026-12-13T06:56:45.975Z"},
        "started": {"type": "string", "format": "date-time", "nullable": true, "description": "When a worker last claimed it; null while queued."},
        "finished": {"type": "string", "format": "date-time", "nullable": true, "description": "When it became successful, failed or dismissed; null before."},
        "message": {"type": "string", "description": "The last progress message, or the error of a failed job."},
        "attempts": {"type": "integer", "minimum": 0, "description": "How many times a worker claimed the job (more than 1 after a restart ran it again)."},
        "scenario": {"allOf": [{"$ref": "#/components/schemas/Scenario"}],
                     "description": "The resolved scenario (every default filled in). Absent in job lists."},
        "problem": {"$ref": "#/components/schemas/Problem"},
        "links": {"type": "array", "items": {"$ref": "#/components/schemas/Link"},
                  "description": "self; and for successful jobs summary, series, series-csv and frame (the first)."}
      }
    },
    "JobList": {
      "type": "object",
      "required": ["jobs", "links"],
      "properties": {
        "jobs": {"type": "array", "items": {"$ref": "#/components/schemas/Job"}, "description": "Newest first, without `scenario`."},
        "links": {"type": "array", "items": {"$ref": "#/components/schemas/Link"}, "description": "self, and next when there are more jobs."}
      }
    },
    "PresetList": {
      "type": "object",
      "required": ["presets"],
      "properties": {
        "presets": {"type": "array", "items": {
          "type": "object",
          "required": ["name", "type", "description", "href"],
          "properties": {
            "name": {"type": "string", "example": "kulluk"},
            "type": {"type": "string", "enum": ["moored", "towed", "impact"]},
            "description": {"type": "string"},
            "href": {"type": "string", "example": "/v1/presets/kulluk"}
          }}}
      }
    },
    "LoadStatistics": {
      "type": "object",
      "description": "Statistics of a global load (the magnitude of the x, y resultant), N, over every time step (not only the series samples).",
      "required": ["max_n", "mean_n", "std_n", "p50_n", "p90_n", "p99_n"],
      "properties": {
        "max_n": {"type": "number", "description": "Maximum, N."},
        "mean_n": {"type": "number", "description": "Mean, N."},
        "std_n": {"type": "number", "description": "Standard deviation, N."},
        "p50_n": {"type": "number", "description": "Median, N."},
        "p90_n": {"type": "number", "description": "90th percentile, N."},
        "p99_n": {"type": "number", "description": "99th percentile, N."}
      }
    },
    "Summary": {
      "type": "object",
      "description": "Moored jobs have ice_load, mooring_load, offset, mooring, ice_field, numerics; towed jobs ice_load, tow_load, offset, ice_field, numerics; impact jobs impact, numerics.",
      "required": ["numerics"],
      "properties": {
        "ice_load": {"allOf": [{"$ref": "#/components/schemas/LoadStatistics"}], "description": "The resultant of the ice contact forces on the structure."},
        "mooring_load": {"allOf": [{"$ref": "#/components/schemas/LoadStatistics"}], "description": "The load the mooring carries (restoring plus damping)."},
        "tow_load": {"allOf": [{"$ref": "#/components/schemas/LoadStatistics"}], "description": "Towed: the resultant towing force."},
        "offset": {
          "type": "object",
          "description": "The structure's centroid displacement from its reference position, and its yaw.",
          "properties": {
            "max_m": {"type": "number", "description": "Largest displacement magnitude, m."},
            "max_x_m": {"type": "number", "description": "m"},
            "min_x_m": {"type": "number", "description": "m"},
            "max_y_m": {"type": "number", "description": "m"},
            "min_y_m": {"type": "number", "description": "m"},
            "max_abs_yaw_rad": {"type": "number", "description": "rad"}
          }
        },
        "mooring": {
          "type": "object",
          "description": "The stiffnesses the lines give at zero offset (stiffness scale included), the natural period from them, and the stiffnesses the damping used.",
          "properties": {
            "kx_n_m": {"type": "number", "description": "N/m"},
            "ky_n_m": {"type": "number", "description": "N/m"},
            "krot_nm_rad": {"type": "number", "description": "N m/rad"},
            "natural_period_s": {"type": "number", "description": "2 pi sqrt(m / K_x), s"},
            "damping_kx_n_m": {"type": "number", "description": "N/m"},
            "damping_ky_n_m": {"type": "number", "description": "N/m"},
            "damping_krot_nm_rad": {"type": "number", "description": "N m/rad"},
            "lines": {"type": "array", "description": "Per line, in the order of mooring.lines (or of the catenary spread's headings): its extremes over the start and every step of the run (docs/mooring.md, \"Per-line results\").",
              "items": {
                "type": "object",
                "required": ["heading_deg", "max_tension_n", "max_anchor_horizontal_n", "max_anchor_vertical_n", "safety_factor"],
                "properties": {
                  "heading_deg": {"type": "number", "description": "Direction fairlead -> anchor at the reference pose, degrees from +x, in [0, 360)."},
                  "max_tension_n": {"type": "number", "description": "Largest tension at the fairlead, N: sqrt(H^2 + V^2) of the elastic catenary, or a curve line's tension."},
                  "max_anchor_horizontal_n": {"type": "number", "description": "Largest horizontal pull on the anchor, N (a curve line: its tension)."},
                  "max_anchor_vertical_n": {"type": "number", "description": "Largest upward pull on the anchor, N: 0 while part of a catenary line rests on the seabed, and always 0 for a curve line."},
                  "safety_factor": {"type": "number", "nullable": true, "description": "mbl_n / max_tension_n, 1; null when the line has no mbl_n, or never carries tension over the run."}
                }
              }}
          }
        },
        "ice_field": {
          "type": "object",
          "properties": {
            "floes": {"type": "integer", "description": "Floes in the run at t = 0."},
            "generators": {"type": "integer", "description": "Voronoi generators of the field."},
            "concentration": {"type": "number", "description": "Achieved area fraction."},
            "mean_floe_size_m": {"type": "number", "description": "m"},
            "min_floe_size_m": {"type": "number", "description": "m"},
            "max_floe_size_m": {"type": "number", "description": "m"},
            "removed_floes": {"type": "integer", "description": "Floes removed at t = 0 for overlapping a structure or wall."},
            "size_histogram": {"type": "array", "items": {
              "type": "object",
              "properties": {"lo_m": {"type": "number"}, "hi_m": {"type": "number"}, "count": {"type": "integer"}}}}
          }
        },
        "impact": {
          "type": "object",
          "properties": {
            "coefficient": {"type": "number", "description": "a of F = a E^exponent (F in MN, E in GJ), least squares in log space."},
            "exponent": {"type": "number", "description": "0.532 (Timco 2011)."},
            "impacts": {"type": "array", "items": {
              "type": "object",
              "properties": {
                "kinetic_energy_gj": {"type": "number", "description": "GJ"},
                "peak_force_mn": {"type": "number", "description": "MN"},
                "impact_speed_m_s": {"type": "number", "description": "m/s"},
                "rebound_speed_m_s": {"type": "number", "description": "m/s"},
                "size_m": {"type": "number", "description": "m"},
                "thickness_m": {"type": "number", "description": "m"}
              }}}
          }
        },
        "numerics": {
          "type": "object",
          "properties": {
            "time_step_s": {"type": "number", "description": "s"},
            "steps": {"type": "integer"},
            "wall_time_s": {"type": "number", "description": "Wall-clock time of the run, s."},
            "floe_steps_per_s": {"type": "number", "description": "Floe-steps per wall-clock second."},
            "floe_steps": {"type": "number", "description": "Sum over steps of the floes in the run."},
            "invalid_contacts": {"type": "integer", "description": "Containment contacts over the run, summed over every step (of every impact in an impact run)."},
            "capped_contacts": {"type": "integer", "description": "Contacts limited by the pressure cap, summed over every step (over every step of every impact in an impact run)."},
            "max_pressure_pa": {"type": "number", "description": "Pa"},
            "outflow_floes": {"type": "integer", "description": "Floes that left past the structure."}
          }
        }
      }
    },
    "Series": {
      "type": "object",
      "required": ["channels", "units", "samples", "data"],
      "properties": {
        "channels": {"type": "array", "items": {"type": "string"}, "description": "The selected channels, in order.", "example": ["t_s", "ice_global_n"]},
        "units": {"type": "object", "additionalProperties": {"type": "string"}, "description": "Unit of each channel (from its name's suffix; \"1\" for none).", "example": {"t_s": "s", "ice_global_n": "N"}},
        "samples": {"type": "integer", "description": "Rows, the length of every column."},
        "data": {"type": "object", "description": "One array per channel; a non-finite value is null.",
                 "additionalProperties": {"type": "array", "items": {"type": "number", "nullable": true}},
                 "example": {"t_s": [0.1165, 10.0228], "ice_global_n": [0, 86634.3]}}
      }
    }
  }
})JSON";

// The scenario: one schema per type, discriminated by `type`. Each type has exactly
// one preset, so the defaults given here are that preset's.
const char* const kScenarioSchemas = R"JSON({
  "Scenario": {
    "description": "A job request: every field is optional except `type`. The scenario resolves as its type's preset (moored: kulluk, towed: hsva, impact: timco) with the request merged over it (objects field by field; arrays and numbers replaced), so the defaults are the preset's (GET /v1/presets/{name} prints them). All errors are reported at once, each with its JSON Pointer; unknown fields, and objects of another type (e.g. `tow` in a moored job), are errors. All numbers must be finite. The resolved scenario in a job is itself a valid request.",
    "oneOf": [
      {"$ref": "#/components/schemas/MooredScenario"},
      {"$ref": "#/components/schemas/TowedScenario"},
      {"$ref": "#/components/schemas/ImpactScenario"}
    ],
    "discriminator": {
      "propertyName": "type",
      "mapping": {
        "moored": "#/components/schemas/MooredScenario",
        "towed": "#/components/schemas/TowedScenario",
        "impact": "#/components/schemas/ImpactScenario"
      }
    }
  },
  "MooredScenario": {
    "type": "object",
    "description": "A moored (or fixed, or driven) floater in drifting ice (docs/model.md §6.3; preset kulluk).",
    "additionalProperties": false,
    "required": ["type"],
    "properties": {
      "type": {"type": "string", "enum": ["moored"]},
      "preset": {"type": "string", "enum": ["kulluk"], "default": "kulluk", "description": "The preset to start from (informational in a resolved scenario)."},
      "seed": {"$ref": "#/components/schemas/Seed"},
      "duration_s": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "maximum": 1000000, "default": 3000, "description": "Simulated time, s, in (0, 1e6]."},
      "output": {"$ref": "#/components/schemas/Output"},
      "ice": {"$ref": "#/components/schemas/MooredIce"},
      "water": {"$ref": "#/components/schemas/Water"},
      "contact": {"$ref": "#/components/schemas/Contact"},
      "numerics": {"$ref": "#/components/schemas/Numerics"},
      "floater": {"$ref": "#/components/schemas/Floater"},
      "mooring": {"$ref": "#/components/schemas/Mooring"},
      "layout": {"$ref": "#/components/schemas/Layout"}
    }
  },
  "TowedScenario": {
    "type": "object",
    "description": "An iceberg towed through an ice basin on two legs (docs/model.md §6.2; preset hsva).",
    "additionalProperties": false,
    "required": ["type"],
    "properties": {
      "type": {"type": "string", "enum": ["towed"]},
      "preset": {"type": "string", "enum": ["hsva"], "default": "hsva", "description": "The preset to start from (informational in a resolved scenario)."},
      "seed": {"$ref": "#/components/schemas/Seed"},
      "duration_s": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "maximum": 1000000, "default": 4000, "description": "Simulated time, s, in (0, 1e6]."},
      "output": {"$ref": "#/components/schemas/Output"},
      "ice": {"$ref": "#/components/schemas/TowedIce"},
      "water": {"$ref": "#/components/schemas/Water"},
      "contact": {"$ref": "#/components/schemas/Contact"},
      "numerics": {"$ref": "#/components/schemas/Numerics"},
      "tow": {"$ref": "#/components/schemas/Tow"}
    }
  },
  "ImpactScenario": {
    "type": "object",
    "description": "Isolated floes driven against a wall, for the contact calibration against Timco (2011) (docs/model.md §6.1; preset timco). No water, no duration, no output settings, no frames.",
    "additionalProperties": false,
    "required": ["type"],
    "properties": {
      "type": {"type": "string", "enum": ["impact"]},
      "preset": {"type": "string", "enum": ["timco"], "default": "timco", "description": "The preset to start from (informational in a resolved scenario)."},
      "seed": {"$ref": "#/components/schemas/Seed"},
      "ice": {"$ref": "#/components/schemas/ImpactIce"},
      "contact": {"$ref": "#/components/schemas/Contact"},
      "numerics": {"$ref": "#/components/schemas/Numerics"},
      "impact": {"$ref": "#/components/schemas/Impact"}
    }
  },
  "Seed": {
    "type": "integer", "format": "int64", "minimum": 0, "default": 1,
    "description": "Random seed of the ice field (and of the impact sample); a run is deterministic for a given scenario (a non-negative integer up to 2^64 - 1)."
  },
  "Point": {
    "type": "array", "minItems": 2, "maxItems": 2, "items": {"type": "number"},
    "description": "A pair of finite numbers [x, y].", "example": [0.0, 0.0]
  },
  "Polygon": {
    "type": "array", "minItems": 3, "maxItems": 128, "items": {"$ref": "#/components/schemas/Point"},
    "description": "A convex, counter-clockwise polygon outline as [x, y] vertices, m: 3..64 vertices for a floe, 3..128 for the floater, coordinates in [-1e7, 1e7], no repeated vertex, not degenerate (docs/scenarios.md, Polygon rules)."
  },
  "Output": {
    "type": "object",
    "additionalProperties": false,
    "properties": {
      "interval_s": {"type": "number", "minimum": 0.000001, "maximum": 1000000, "default": 0.5, "description": "Series sampling interval, s, in [1e-6, 1e6]: a row at t = 0 and one every interval after it, interpolated between time steps, also when the step is longer than the interval (the step is never shortened for the output). Summary statistics use every step regardless."},
      "frames": {"type": "integer", "minimum": 0, "maximum": 1000, "default": 10, "description": "SVG snapshots evenly spaced over the run (the first at t = 0), 0..1000."},
      "line_tensions": {"type": "boolean", "default": false, "description": "Moored jobs: add the series channels line_K_tension_n (K = 1 .. number of lines), every line's fairlead tension in N (docs/mooring.md, \"Per-line results\"). Off by default so that default series stay small; true is refused for towed jobs."}
    }
  },
  "MooredIce": {
    "type": "object",
    "additionalProperties": false,
    "description": "The ice field: a Voronoi field of floes placed upstream of the floater and drifting with the current.",
    "properties": {
      "concentration": {"type": "number", "minimum": 0, "maximum": 1, "exclusiveMaximum": true, "default": 0.5, "description": "Target area fraction, 1 (dimensionless), in [0, 1); 0 is open water."},
      "thickness_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 1.0, "description": "Ice thickness, m, > 0."},
      "mean_floe_size_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 50, "description": "Mean caliper diameter of the floes, m, > 0."},
      "field_length_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 1560, "description": "Field length along the drift (x), m, > 0."},
      "field_width_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 1180, "description": "Field width across the drift (y), m, > 0."},
      "density_kg_m3": {"type": "number", "minimum": 100, "maximum": 1025, "default": 920, "description": "Ice density, kg/m^3, in [100, 1025]."},
      "tessellations": {"type": "integer", "minimum": 1, "maximum": 100, "default": 2, "description": "Voronoi relaxations of the field generator, 1..100 (2 = one relaxation)."},
      "floes_m": {"type": "array", "maxItems": 100000, "items": {"$ref": "#/components/schemas/Polygon"}, "description": "User-placed floes (world frame, m), replacing the generated field when non-empty: at most 100,000 floes and 500,000 vertices in all, each inside the ice domain, none overlapping another."}
    }
  },
  "TowedIce": {
    "type": "object",
    "additionalProperties": false,
    "description": "The ice field filling the basin ahead of the iceberg, at rest. The basin's size is `tow.basin_length_m` x `tow.basin_width_m`.",
    "properties": {
      "concentration": {"type": "number", "minimum": 0, "maximum": 1, "exclusiveMaximum": true, "default": 0.71, "description": "Target area fraction, 1 (dimensionless), in [0, 1); 0 is open water."},
      "thickness_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 1.16, "description": "Ice thickness, m, > 0."},
      "mean_floe_size_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 41.8, "description": "Mean caliper diameter of the floes, m, > 0."},
      "density_kg_m3": {"type": "number", "minimum": 100, "maximum": 1025, "default": 920, "description": "Ice density, kg/m^3, in [100, 1025]."},
      "tessellations": {"type": "integer", "minimum": 1, "maximum": 100, "default": 2, "description": "Voronoi relaxations of the field generator, 1..100."},
      "floes_m": {"type": "array", "maxItems": 100000, "items": {"$ref": "#/components/schemas/Polygon"}, "description": "User-placed floes (world frame, m), replacing the generated field when non-empty: at most 100,000 floes and 500,000 vertices in all, each inside the ice domain, none overlapping another."}
    }
  },
  "ImpactIce": {
    "type": "object",
    "additionalProperties": false,
    "description": "Ice properties of the impacting floes (their sizes, thicknesses and speeds are in `impact`).",
    "properties": {
      "density_kg_m3": {"type": "number", "minimum": 100, "maximum": 1025, "default": 920, "description": "Ice density, kg/m^3, in [100, 1025]."},
      "tessellations": {"type": "integer", "minimum": 1, "maximum": 100, "default": 2, "description": "Voronoi relaxations of the field the floes are cut from, 1..100."}
    }
  },
  "Water": {
    "type": "object",
    "additionalProperties": false,
    "description": "Water and drag on the floes (docs/model.md §4).",
    "properties": {
      "current_m_s": {"type": "array", "minItems": 2, "maxItems": 2, "items": {"type": "number", "minimum": -20, "maximum": 20},
                      "description": "Current velocity [x, y], m/s, each in [-20, 20]. Default: [0.5, 0] moored, [0, 0] towed."},
      "density_kg_m3": {"type": "number", "minimum": 500, "maximum": 2000, "default": 1025, "description": "Water density, kg/m^3, in [500, 2000]."},
      "form_drag": {"type": "number", "minimum": 0, "default": 1.0, "description": "Form drag coefficient C_f of floes, 1, >= 0."},
      "skin_drag": {"type": "number", "minimum": 0, "default": 0.002, "description": "Skin drag coefficient C_s of floes, 1, >= 0."},
      "rotational_drag": {"type": "number", "minimum": 0, "default": 1.0, "description": "Rotational drag coefficient C_r of floes, 1, >= 0."},
      "added_mass": {"type": "number", "minimum": 0, "maximum": 10, "default": 0.1, "description": "Added-mass coefficient C_m of floes, 1, in [0, 10]."},
      "sheltering": {"type": "string", "enum": ["reconstructed", "none"], "default": "reconstructed", "description": "How the field weakens form drag: `reconstructed` S(c) of docs/model.md §4, or `none` (S = 1)."},
      "drag": {"type": "boolean", "default": true, "description": "false switches every water force off."}
    }
  },
  "Contact": {
    "type": "object",
    "additionalProperties": false,
    "description": "The contact law (docs/model.md §2).",
    "properties": {
      "elastic_modulus_pa": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 1000000, "description": "Contact elastic modulus E, Pa, > 0 (a calibrated contact stiffness, not the physical modulus of sea ice)."},
      "stiffness_ratio": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 0.38, "description": "Tangential / normal stiffness eta, 1, > 0."},
      "restitution": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "maximum": 1, "default": 0.1, "description": "Coefficient of restitution e, 1, in (0, 1]."},
      "friction_ice_ice": {"type": "number", "minimum": 0, "default": 0.3, "description": "Friction coefficient ice-ice, 1, >= 0."},
      "friction_ice_structure": {"type": "number", "minimum": 0, "default": 0.05, "description": "Friction coefficient ice-structure, 1, >= 0."},
      "friction_ice_wall": {"type": "number", "minimum": 0, "default": 0.05, "description": "Friction coefficient ice-wall, 1, >= 0."},
      "pressure_cp_pa": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 3000000, "description": "Pressure-area coefficient C_P, Pa, > 0."},
      "pressure_dp": {"type": "number", "minimum": -1, "exclusiveMinimum": true, "maximum": 0, "default": -0.4, "description": "Pressure-area exponent D_P, 1, in (-1, 0]."},
      "pressure_cap": {"type": "boolean", "default": true, "description": "Apply the pressure cap (off only to test the bare law)."},
      "wall_length_scale": {"type": "string", "enum": ["half_space", "centroid"], "default": "half_space", "description": "The length scale l of Eq. 3 against a wall: half_space, l = 4 r_floe (the wall as r -> infinity), or centroid, 4 r1 r2 / (r1 + r2) with the wall's own centroid (docs/model.md §2)."},
      "structure_length_scale": {"type": "string", "enum": ["centroid", "half_space"], "default": "centroid", "description": "The length scale l of Eq. 3 against a structure (floater, iceberg): centroid, 4 r1 r2 / (r1 + r2) with the structure's centroid, or half_space, l = 4 r_floe (docs/model.md §2)."},
      "damping": {"type": "string", "enum": ["area_rate", "normal_velocity"], "default": "area_rate", "description": "Normal damping: area_rate, 2 zeta_n sqrt(E h m*) (A_now - A_prev) / (l dt) (Eq. 4), or normal_velocity, 2 zeta_n sqrt(k_n m*) v_n with k_n = E h l_c / l and v_n the normal approach speed at the contact point (docs/model.md §2)."}
    }
  },
  "Numerics": {
    "type": "object",
    "additionalProperties": false,
    "properties": {
      "time_step_s": {"type": "number", "nullable": true, "minimum": 0, "exclusiveMinimum": true, "default": null, "description": "A fixed time step, s, > 0; null for the automatic step. Refused above the stability bound unless force_time_step."},
      "time_step_factor": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "maximum": 1, "default": 0.05, "description": "Factor of the automatic step dt = factor pi sqrt(m_min / (E h)), 1, in (0, 1]."},
      "force_time_step": {"type": "boolean", "default": false, "description": "Accept a time_step_s above the bound."}
    }
  },
  "Floater": {
    "type": "object",
    "additionalProperties": false,
    "description": "The moored structure. Its waterline is a circle (`diameter_m`, drawn as a regular polygon of `vertices` sides and equal area) or an explicit outline (`polygon_m`): the two are alternatives. Giving one in a request drops the preset's other; when a request gives both, `polygon_m` is used.",
    "properties": {
      "diameter_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 70, "description": "Waterline diameter, m, > 0 (alternative to polygon_m)."},
      "polygon_m": {"allOf": [{"$ref": "#/components/schemas/Polygon"}], "description": "Waterline outline in the body frame (around the centroid), m, at least 3 vertices (alternative to diameter_m)."},
      "vertices": {"type": "integer", "minimum": 8, "maximum": 128, "default": 64, "description": "Sides of the circle's polygon, 8..128."},
      "mass_kg": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 28000000, "description": "Mass, kg, > 0."},
      "yaw_inertia_kg_m2": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 1640000000, "description": "Yaw moment of inertia, kg m^2, > 0."},
      "initial_offset_m": {"type": "array", "minItems": 2, "maxItems": 2, "items": {"type": "number", "minimum": -1000, "maximum": 1000},
                           "default": [0, 0], "description": "Start displaced from the mooring's equilibrium [x, y], m, each in [-1000, 1000]."},
      "drive_velocity_m_s": {"type": "array", "minItems": 2, "maxItems": 2, "items": {"type": "number", "minimum": -20, "maximum": 20},
                             "default": [0, 0], "description": "The prescribed velocity [x, y] in mooring mode `driven`, m/s, each in [-20, 20]."},
      "drag": {"$ref": "#/components/schemas/StructureDrag"}
    }
  },
  "StructureDrag": {
    "type": "object",
    "additionalProperties": false,
    "description": "Water drag on the structure (off in the reference case).",
    "properties": {
      "enabled": {"type": "boolean", "default": false},
      "form_drag": {"type": "number", "minimum": 0, "default": 0.37, "description": "Form drag coefficient C_f of the structure, 1, >= 0."},
      "draft_m": {"type": "number", "minimum": 0, "default": 0, "description": "Submerged depth the drag acts on, m, >= 0."},
      "width_m": {"type": "number", "minimum": 0, "default": 0, "description": "Width facing the flow, m, >= 0."}
    }
  },
  "Mooring": {
    "type": "object",
    "additionalProperties": false,
    "description": "The mooring (docs/mooring.md). The lines are either explicit (`lines`, each with its tension-offset curve) or a spread of identical catenary lines whose curve the service computes (`catenary`): the two are alternatives. Giving one in a request drops the preset's other; with neither, the preset's catenary is used; when a request gives both, `lines` are used.",
    "properties": {
      "mode": {"type": "string", "enum": ["moored", "fixed", "driven"], "default": "moored", "description": "moored: free on its lines; fixed: held still (the support carries the ice load); driven: moved at floater.drive_velocity_m_s."},
      "stiffness_scale": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 1.0, "description": "Factor on every line's tension, 1, > 0 (the paper's soft case is 0.05)."},
      "damping_ratio": {"type": "number", "minimum": 0, "maximum": 1, "exclusiveMaximum": true, "default": 0.04, "description": "Mooring damping ratio zeta, 1, in [0, 1)."},
      "kx_n_m": {"type": "number", "nullable": true, "minimum": 0, "exclusiveMinimum": true, "default": 3130000, "description": "Surge stiffness the damping uses, N/m, > 0; null: derived from the lines."},
      "ky_n_m": {"type": "number", "nullable": true, "minimum": 0, "exclusiveMinimum": true, "default": 3130000, "description": "Sway stiffness the damping uses, N/m, > 0; null: derived from the lines."},
      "krot_nm_rad": {"type": "number", "nullable": true, "minimum": 0, "exclusiveMinimum": true, "default": 635000000, "description": "Yaw stiffness the damping uses, N m/rad, > 0; null: derived from the lines."},
      "out_of_range": {"type": "string", "enum": ["error", "extrapolate"], "default": "error", "description": "A line leaving its curve's range fails the job (`error`, naming the line, offset and range) or extends the end segments (`extrapolate`)."},
      "lines": {"type": "array", "minItems": 1, "maxItems": 64, "items": {"$ref": "#/components/schemas/MooringLine"}, "description": "Explicit lines (alternative to catenary)."},
      "catenary": {"$ref": "#/components/schemas/Catenary"}
    }
  },
  "MooringLine": {
    "type": "object",
    "additionalProperties": false,
    "required": ["fairlead_m", "anchor_m", "curve"],
    "properties": {
      "fairlead_m": {"allOf": [{"$ref": "#/components/schemas/Point"}], "description": "Fairlead [x, y] in the body frame, relative to the floater's centroid, m."},
      "anchor_m": {"allOf": [{"$ref": "#/components/schemas/Point"}], "description": "Anchor [x, y] in the world frame (the floater's reference centroid at 0, 0), m."},
      "curve": {"type": "array", "minItems": 2, "maxItems": 1000, "items": {"$ref": "#/components/schemas/Point"},
                "description": "Tension-offset curve as [offset_m, tension_n] pairs (m, N), at least 2: offsets strictly increasing, tensions non-decreasing.",
                "example": [[0, 0], [10, 1000000], [20, 3000000]]},
      "mbl_n": {"type": "number", "nullable": true, "minimum": 0, "exclusiveMinimum": true, "default": null, "description": "Minimum breaking load of the line, N, > 0; gives its summary safety_factor. null: none."}
    }
  },
  "Catenary": {
    "type": "object",
    "additionalProperties": false,
    "description": "A spread of identical catenary lines, evenly spaced in heading (alternative to lines).",
    "properties": {
      "count": {"type": "integer", "minimum": 3, "maximum": 64, "default": 12, "description": "Number of lines, 3..64."},
      "water_depth_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 32, "description": "Fairlead height above the seabed, m, > 0."},
      "length_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 650, "description": "Unstretched line length, m, > water_depth_m."},
      "ea_n": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 500000000, "description": "Axial rigidity EA, N, > 0."},
      "wet_weight_n_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 2011, "description": "Submerged weight per length, N/m, > 0."},
      "pretension_n": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 2000000, "description": "Horizontal tension at zero offset, N, > 0."},
      "first_heading_deg": {"type": "number", "minimum": -360, "maximum": 360, "default": 15, "description": "Heading of the first line from +x, degrees, in [-360, 360]."},
      "seabed_friction": {"type": "number", "minimum": 0, "default": 0, "description": "Seabed friction coefficient C_B, 1, >= 0."},
      "mbl_n": {"type": "number", "nullable": true, "minimum": 0, "exclusiveMinimum": true, "default": null, "description": "Minimum breaking load of each line, N, > 0; gives summary.mooring.lines[].safety_factor. null: none."}
    }
  },
  "Layout": {
    "type": "object",
    "additionalProperties": false,
    "properties": {
      "upstream_gap_m": {"type": "number", "minimum": 0, "default": 10, "description": "From the ice field's downstream edge to the floater's upstream side, m, >= 0."},
      "outflow_distance_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 300, "description": "Floes this far past the floater leave the run, m, > 0."}
    }
  },
  "Tow": {
    "type": "object",
    "additionalProperties": false,
    "description": "The towed iceberg, its two legs and the basin. The basin runs along +x from 0 with side walls at y = +-basin_width_m / 2.",
    "properties": {
      "speed_schedule": {"type": "array", "minItems": 1, "maxItems": 1000,
                         "items": {"type": "array", "minItems": 2, "maxItems": 2, "items": {"type": "number", "minimum": -10000000, "maximum": 10000000}},
                         "default": [[0, 0.0], [120, 0.7], [2000, 0.7], [2100, 0.82]],
                         "description": "Carriage speed as piecewise linear [time_s, speed_m_s] pairs (s, m/s), held after the last; times strictly increasing."},
      "line_stiffness_n_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 4780000, "description": "Stiffness of each leg k = EA / l, N/m, > 0."},
      "line_length_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 400, "description": "Unstretched leg length, m, > 0."},
      "leg_angle_deg": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "maximum": 90, "default": 84.6, "description": "Each leg's angle from the lateral (y) axis, degrees, in (0, 90]."},
      "iceberg_diameter_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 76, "description": "Iceberg waterline diameter, m, > 0."},
      "iceberg_thickness_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 26, "description": "Iceberg draft for drag and contact, m, > 0."},
      "iceberg_density_kg_m3": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 887, "description": "Iceberg density, kg/m^3, > 0."},
      "form_drag": {"type": "number", "minimum": 0, "default": 0.37, "description": "Form drag coefficient C_f of the iceberg, 1, >= 0."},
      "basin_width_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 400, "description": "Basin width, m, > iceberg_diameter_m."},
      "basin_length_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 3120, "description": "Basin length, m, > 0."}
    }
  },
  "Impact": {
    "type": "object",
    "additionalProperties": false,
    "description": "The sample of wall impacts (docs/model.md §6.1): each floe's kinetic energy, speed and thickness are drawn log-uniformly from their ranges; its size then follows from the mass the energy needs, clamped to the size range (the energy is recomputed). Each max must be >= its min.",
    "properties": {
      "count": {"type": "integer", "minimum": 1, "maximum": 100000, "default": 530, "description": "Number of impacts, 1..100000."},
      "orientation": {"type": "string", "enum": ["random", "edge", "mixed"], "default": "edge", "description": "How a floe meets the wall: at a random heading, with its longest edge flat against it (the stiffest, most loaded case), or each impact one of the two with equal odds."},
      "min_energy_gj": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 1e-12, "description": "Smallest kinetic energy, GJ, > 0."},
      "max_energy_gj": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 1.0, "description": "Largest kinetic energy, GJ, >= min_energy_gj."},
      "min_size_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 0.05, "description": "Smallest floe mean caliper diameter, m, > 0."},
      "max_size_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 1000, "description": "Largest floe size, m, >= min_size_m."},
      "min_thickness_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 0.1, "description": "Smallest thickness, m, > 0."},
      "max_thickness_m": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 5, "description": "Largest thickness, m, >= min_thickness_m."},
      "min_speed_m_s": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 0.05, "description": "Smallest impact speed, m/s, > 0."},
      "max_speed_m_s": {"type": "number", "minimum": 0, "exclusiveMinimum": true, "default": 5, "description": "Largest impact speed, m/s, >= min_speed_m_s."},
      "start_gap_fraction": {"type": "number", "minimum": 0, "maximum": 0.1, "default": 0.001, "description": "The floe starts this fraction of its size clear of the wall, [0, 0.1]; with no water it flies at its speed until it touches, so the gap only sets where the first contact falls within a step."}
    }
  }
})JSON";

// Bearer tokens (server/auth.h, docs/api.md "Authentication and ownership"): with
// `icedem serve --tokens`, the job routes and /metrics need one.
void add_bearer_tokens(nlohmann::json& j) {
  using nlohmann::json;
  j["components"]["securitySchemes"]["bearer"] = {
      {"type", "http"},
      {"scheme", "bearer"},
      {"description",
       "With `icedem serve --tokens FILE`: `Authorization: Bearer <token>`. A user token "
       "sees only its own jobs (another's are 404); an admin token sees all and /metrics. "
       "Without --tokens no token is needed."}};
  const json unauthorized = {
      {"description", "`unauthorized`: no token, or not a valid one (tokens on)."},
      {"headers",
       {{"WWW-Authenticate",
         {{"schema", {{"type", "string"}}}, {"example", "Bearer realm=\"icedem\""}}}}},
      {"content",
       {{"application/problem+json", {{"schema", {{"$ref", "#/components/schemas/Problem"}}}}}}}};
  for (auto& [path, item] : j["paths"].items()) {
    if (path.rfind("/v1/jobs", 0) != 0 && path != "/metrics") continue;
    for (auto& [method, op] : item.items()) {
      if (!op.is_object() || !op.contains("responses")) continue;
      op["security"] = json::array({{{"bearer", json::array()}}, json::object()});
      op["responses"]["401"] = unauthorized;
    }
  }
  const json forbidden = {
      {"content",
       {{"application/problem+json", {{"schema", {{"$ref", "#/components/schemas/Problem"}}}}}}}};
  j["paths"]["/metrics"]["get"]["responses"]["403"] = forbidden;
  j["paths"]["/metrics"]["get"]["responses"]["403"]["description"] =
      "`forbidden`: a user token (tokens on); the metrics are for admin tokens.";
  j["paths"]["/v1/jobs"]["get"]["responses"]["403"] = forbidden;
  j["paths"]["/v1/jobs"]["get"]["responses"]["403"]["description"] =
      "`forbidden`: a user token asked for another `owner`'s jobs (tokens on).";
  if (j["paths"].contains("/v1/jobs") && j["paths"]["/v1/jobs"].contains("post")) {
    j["paths"]["/v1/jobs"]["post"]["responses"]["429"] = {
        {"description",
         "`quota-exceeded`: the token already has its `max_queued` accepted + running jobs "
         "(retry after the Retry-After seconds, or dismiss some)."},
        {"headers", {{"Retry-After", {{"$ref", "#/components/headers/RetryAfter"}}}}},
        {"content",
         {{"application/problem+json", {{"schema", {{"$ref", "#/components/schemas/Problem"}}}}}}}};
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
  j["components"]["schemas"]["Job"]["properties"]["owner"] = {
      {"type", "string"},
      {"nullable", true},
      {"description", "The name of the token that submitted it; null without tokens."}};
}

}  // namespace

const std::string& openapi_document() {
  static const std::string doc = [] {
    nlohmann::json j = nlohmann::json::parse(kHead);
    j["info"]["version"] = kVersion;
    j["paths"].update(nlohmann::json::parse(kResultPaths));
    j["components"] = nlohmann::json::parse(kComponents);
    j["components"]["schemas"].update(nlohmann::json::parse(kScenarioSchemas));
    add_bearer_tokens(j);
    return j.dump(2);
  }();
  return doc;
}

}  // namespace icedem::server
