// The OpenAPI 3 document of the service, served at GET /v1/openapi.json.
//
// The document is the behaviour of server/api_routes.cc and server/job_service.cc written
// down: every route, parameter, header, status code and problem slug. Change it together
// with them (docs/api.md is the prose companion).
//
// The scenario's schemas are generated from the field table (server/openapi_scenario.h):
// ScenarioRequest for what a request may send, Scenario for the resolved document. The
// rest is kept as raw string literals, each a complete JSON document of its own (ISO C++
// only guarantees string literals of 64 KiB, and -Wpedantic warns above it, also after
// concatenation of adjacent literals): the head with the job paths, the result paths and
// the shared components. openapi_document() parses and merges them once.
#include <nlohmann/json.hpp>

#include "api/presets.h"
#include "icedem/version.h"
#include "server/api_routes.h"
#include "server/openapi_scenario.h"
#include "server/openapi_studies.h"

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
        "summary": "Health check (the store answers; as /v1/health/ready, kept for existing clients)",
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
    "/v1/health/live": {
      "get": {
        "tags": ["service"],
        "operationId": "getLiveness",
        "summary": "Liveness probe (is the process up?)",
        "description": "200 while the process serves, whatever the job store does: a store outage is no reason to restart the process (Kubernetes livenessProbe, a container HEALTHCHECK). 503 `stopping` once it is shutting down.",
        "responses": {
          "200": {
            "description": "The process is up.",
            "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Health"},
                        "example": {"status": "ok", "version": "0.1.0", "server_id": "web-1-4242"}}}
          },
          "503": {
            "description": "The server is shutting down.",
            "headers": {"Retry-After": {"$ref": "#/components/headers/RetryAfter"}},
            "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Health"},
                        "example": {"status": "stopping", "version": "0.1.0", "server_id": "web-1-4242",
                                    "detail": "the server is shutting down"}}}
          }
        }
      }
    },
    "/v1/health/ready": {
      "get": {
        "tags": ["service"],
        "operationId": "getReadiness",
        "summary": "Readiness probe (can it take requests?)",
        "description": "200 when the job store answers a trivial query; 503 with Retry-After while it cannot (a database restart, a busy or full store) or once the server is shutting down, so that a balancer (Kubernetes readinessProbe) sends requests elsewhere.",
        "responses": {
          "200": {
            "description": "Ready.",
            "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Health"},
                        "example": {"status": "ok", "version": "0.1.0", "server_id": "web-1-4242"}}}
          },
          "500": {"$ref": "#/components/responses/InternalError"},
          "503": {
            "description": "The job store cannot answer (`unavailable`; the cause is in the service's log), or the server is `stopping`.",
            "headers": {"Retry-After": {"$ref": "#/components/headers/RetryAfter"}},
            "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Health"},
                        "example": {"status": "unavailable", "version": "0.1.0", "server_id": "web-1-4242",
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
              "schema": {"$ref": "#/components/schemas/ScenarioRequest"},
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
          {"name": "study", "in": "query", "required": false, "description": "Only the jobs of this study.",
           "schema": {"type": "string", "pattern": "^[0-9]+$"}},
          {"name": "tag", "in": "query", "required": false, "description": "Only jobs with this tag.",
           "schema": {"type": "string", "minLength": 1, "maxLength": 64}},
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
       "schema": {"type": "string"}}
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
      "description": "icedem_jobs{state} (gauge: jobs in the store by status), icedem_job_run_seconds (histogram of finished runs' wall time, s), icedem_job_runs_total{outcome=successful|failed|cancelled} (counter), icedem_http_requests_total{route,code} (counter; ids in routes replaced by {id}), icedem_workers (gauge: simulation threads), icedem_server_info{server_id,version} (gauge, always 1: which server answered). Every figure but icedem_jobs is this process's own; icedem_jobs counts the shared store.",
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
      "description": "An RFC 9457 problem details object. Problem types (`type` = `/problems/<slug>`): bad-request 400, malformed-json 400, invalid-query 400, unauthorized 401, forbidden 403, not-found 404, result-not-ready 404, no-result 404, method-not-allowed 405 (with an `Allow` header), job-finished 409, payload-too-large 413, uri-too-long 414, unsupported-media-type 415, misdirected-request 421, request-header-fields-too-large 431, invalid-scenario 422, invalid-study 422, too-costly 422, idempotency-key-reused 422, invalid-input 422, quota-exceeded 429, internal-error 500, queue-full 503, unavailable 503, over-capacity 503. A failed job carries its failure as `problem` with type run-failed, whose status is that of the cause (422 for input the run itself found invalid, e.g. a mooring line leaving its tension curve, with the field in `errors`; 500 otherwise). Any other HTTP error is http-<code>.",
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
        "status": {"type": "string", "enum": ["ok", "unavailable", "stopping"], "description": "`stopping` only from /v1/health/live and /v1/health/ready, once the server is shutting down."},
        "version": {"type": "string", "description": "The icedem version (with the git commit)."},
        "server_id": {"type": "string", "description": "From /v1/health/live and /v1/health/ready: this server's id (`--server-id`, or host name and pid), which tells apart the servers behind one balancer."},
        "detail": {"type": "string", "description": "With `unavailable` or `stopping`: what is wrong, in words."}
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
        "scenario": {"oneOf": [{"$ref": "#/components/schemas/Scenario"}],
                     "description": "The resolved scenario (every default filled in). Absent in job lists."},
        "problem": {"$ref": "#/components/schemas/Problem"},
        "name": {"type": "string", "nullable": true, "description": "Its study's name (null for a job submitted alone)."},
        "tags": {"type": "array", "items": {"type": "string"}, "description": "Its study's tags ([] for a job submitted alone)."},
        "study": {"type": "string", "nullable": true, "description": "The study it belongs to (null for none)."},
        "study_point": {"type": "integer", "minimum": 0, "description": "Its point's index in the study's `definition.points` (only for a study's job)."},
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
    if (path.rfind("/v1/jobs", 0) != 0 && path.rfind("/v1/studies", 0) != 0 && path != "/metrics") {
      continue;
    }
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
    j["components"]["schemas"].update(scenario_component_schemas());
    j["paths"].update(study_openapi_paths());
    j["components"]["schemas"].update(study_openapi_schemas());
    j["components"]["parameters"]["StudyId"] = {
        {"name", "id"},
        {"in", "path"},
        {"required", true},
        {"description", "Study id (digits)."},
        {"schema", {{"type", "string"}, {"pattern", "^[0-9]+$"}}}};
    j["tags"].push_back(
        {{"name", "studies"}, {"description", "Sweeps and seed ensembles as one request"}});
    auto& preset_names = j["paths"]["/v1/presets/{name}"]["parameters"][0]["schema"]["enum"];
    for (const api::PresetInfo& p : api::preset_list()) preset_names.push_back(p.name);
    add_bearer_tokens(j);
    return j.dump(2);
  }();
  return doc;
}

}  // namespace icedem::server
