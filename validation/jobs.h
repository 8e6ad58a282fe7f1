// The runs of `icedem validate`: independent scenario requests, run on a pool of worker
// threads. A run's result does not depend on the thread it ran on nor on the order.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "core/run.h"
#include "core/scenario.h"

namespace icedem::validation {

// One independent run of the report.
struct Job {
  std::string name;        // for progress lines
  nlohmann::json request;  // the scenario request (resolved over its preset)
  double cost = 1.0;       // relative, to start the long runs first
};

struct JobOutcome {
  std::optional<Result<RunResult>> result;
  Scenario scenario;
  std::string error;  // validation or run failure
  double wall_s = 0.0;
  bool ok() const { return error.empty() && result && result->ok(); }
  const RunResult& run() const { return **result; }
};

// Runs every job on min(threads, jobs) worker threads (threads 0: the hardware's
// concurrency), the costliest first; progress lines on `err`, serialised, each
// starting with `prefix` (the command's name). Outcomes in job order.
std::vector<JobOutcome> run_jobs(const std::vector<Job>& jobs, std::ostream& err,
                                 unsigned threads = 0, const std::string& prefix = "validate");

}  // namespace icedem::validation
