// A study's results: per point, each load channel's run maxima over the seeds and
// their statistics (docs/studies.md): mean, spread, the Gumbel fit with standard
// errors and profile intervals, the expected maximum and the return level of the
// study's exposure, a goodness-of-fit figure. As JSON, as CSV (one row per point,
// flattened column names), and as an SVG plot of one channel against one field.
//
// Thread safety: pure functions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"

namespace icedem::api {

// One job of the study as the results need it.
struct StudyJobOutcome {
  int64_t job_id = 0;
  std::size_t point = 0;
  std::uint64_t seed = 0;
  std::string status;                     // the job's status
  std::optional<nlohmann::json> summary;  // a successful job's summary
  double duration_s = 0.0;                // its scenario's duration (0 when it has none)
};

// The channels of a study's results: name (with unit), and where a job summary holds
// that run's maximum.
struct StudyChannel {
  const char* name;     // e.g. "ice_load_n"
  const char* section;  // summary object, e.g. "ice_load"
  const char* key;      // its maximum, e.g. "max_n"
};
const std::vector<StudyChannel>& study_channels();

// Confidence of the profile intervals reported.
inline constexpr double kStudyConfidence = 0.95;

// The statistics of a set of maxima (a point's seeds, or one run's blocks): count,
// mean, std (n - 1), min, max, the Gumbel fit with standard errors and profile
// intervals, the expected maximum and return level of `exposure_over_run` maxima'
// worth of exposure (0: none), Anderson-Darling; null where a figure needs more.
nlohmann::json maxima_stats_json(const std::vector<double>& maxima, double exposure_over_run);

// The block maxima of one run's series channel (times t_s, values) over blocks of
// block_s seconds and their statistics for an exposure of exposure_s:
// {"block_s", "blocks", "maxima", "exposure_over_block", "stats"}.
nlohmann::json block_extremes_json(const std::vector<double>& t_s,
                                   const std::vector<double>& values, double block_s,
                                   double exposure_s);

// `study` is the stored (resolved) study: its "points", "seeds", "exposure_s" and
// "fields" are read. Jobs absent (purged) or not successful leave null maxima.
nlohmann::json study_results_json(const nlohmann::json& study,
                                  const std::vector<StudyJobOutcome>& jobs);
std::string study_results_csv(const nlohmann::json& results);

// The SVG plot of channel `y` (a study_channels() name) against
// field `x` (one of the study's fields, with numeric values): each point's mean with
// its min and max. InvalidArgument naming the parameter when either is unknown.
Result<std::string> study_plot_svg(const nlohmann::json& study, const nlohmann::json& results,
                                   const std::string& x, const std::string& y);

}  // namespace icedem::api
