// `icedem validate` as a library: the reference cases of docs/model.md §6 (impact
// calibration at 1, 10 and 100 MPa, towed iceberg, moored floater: free decay, static
// offset, concentration sweep, the 20% and 90% peaks over seeds) as jobs, and the
// report built from their outcomes: report.md (tables, checks, targets, the SVG plots
// next to it) and report.json (every number of the report). Every reference number,
// band and tolerance comes from validation/references.h. The report does not depend on
// the number of threads.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "validation/analysis.h"
#include "validation/jobs.h"

namespace icedem::validation {

// The runs of the report, in report order, and where each case's runs start.
struct JobPlan {
  std::vector<Job> jobs;
  size_t impact_first = 0, towed_first = 0, decay_index = 0, sweep_first = 0, peaks_first = 0;
};
JobPlan validation_jobs(bool quick);

struct ValidationReport {
  std::string markdown;                                    // report.md
  nlohmann::json doc;                                      // report.json
  std::vector<std::pair<std::string, std::string>> files;  // the plots: name, SVG text
  std::vector<Check> checks;
  std::vector<Target> targets;
  bool passed = false;        // every check passed: the exit code
  size_t targets_missed = 0;  // of targets
  std::string targets_line;   // "N of M paper targets missed"
};

// The report of the plan's outcomes (outcomes[i] is plan.jobs[i]'s).
ValidationReport build_report(const JobPlan& plan, const std::vector<JobOutcome>& outcomes,
                              bool quick);

}  // namespace icedem::validation
