#include "server/cost_check.h"

#include <sstream>

#include "api/field_paths.h"

namespace icedem::server {

namespace {

api::Problem too_costly(const std::string& detail) {
  return api::Problem{422, "too-costly", "Job too costly", detail, {}};
}

std::string over(const char* what, double figure, const char* unit, double limit,
                 const char* hint) {
  std::ostringstream d;
  d.precision(4);
  d << "the job's estimated " << what << " is " << figure << " " << unit
    << ", above this service's limit of " << limit << " (" << hint << ")";
  return d.str();
}

}  // namespace

std::optional<api::Problem> check_cost(const Scenario& scenario, const CostLimits& limits,
                                       CostEstimate* estimate) {
  Result<CostEstimate> e = estimate_cost(scenario);
  if (!e.ok()) {
    // The status message is ours (core's), never client text.
    return too_costly(
        "the job's cost cannot be estimated, so it is refused: " + e.status().message() +
        (e.status().field().empty() ? "" : " (at " + api::field_path(e.status().field()) + ")"));
  }
  if (estimate != nullptr) *estimate = *e;
  if (e->floe_steps > limits.max_floe_steps) {
    return too_costly(over("cost", e->floe_steps, "floe-steps", limits.max_floe_steps,
                           "reduce duration_s, the field or its concentration, or raise the "
                           "floe size"));
  }
  if (e->memory_bytes > limits.max_memory_bytes) {
    return too_costly(over("peak memory", e->memory_bytes, "bytes", limits.max_memory_bytes,
                           "reduce the field, output.frames, or the series length"));
  }
  if (e->series_samples > limits.max_series_samples) {
    return too_costly(over("series length", e->series_samples, "samples per channel",
                           limits.max_series_samples,
                           "raise output.interval_s or reduce duration_s"));
  }
  return std::nullopt;
}

}  // namespace icedem::server
