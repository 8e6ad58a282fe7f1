// Serialisation of results: the summary object, the series (JSON and CSV) and the
// SVG frames, under the stable names of docs/api.md (units in every name).
//
// Thread safety: pure functions.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/run.h"

namespace icedem::api {

// The summary object (docs/api.md, "Stable names"). `wall_time_s` is the caller's measurement
// (the core reads no clock); floe_steps_per_s is derived from it.
nlohmann::json summary_to_json(const Summary& summary, ScenarioType type, double wall_time_s);

// Series selection: channels (empty = all), a time window on t_s, and decimation.
struct SeriesQuery {
  std::vector<std::string> channels;
  double from_s = -HUGE_VAL;
  double to_s = HUGE_VAL;
  int every = 1;  // keep every n-th sample
};

// The rows of `series` a query keeps (indices). An error's message gives the rule and,
// when `parameter` is given, *parameter the query parameter at fault ("every", "from_s").
Result<std::vector<size_t>> select_rows(const Series& series, const SeriesQuery& query,
                                        std::string* parameter = nullptr);
// The channels a query keeps (indices); an error names the unknown channel.
Result<std::vector<int>> select_channels(const Series& series, const SeriesQuery& query);

// CSV: a header row of channel names, then one row per sample; numbers with 17
// significant digits (round-trip exact).
std::string series_to_csv(const Series& series, const std::vector<int>& channels,
                          const std::vector<size_t>& rows);
// JSON: {"channels": [...], "units": {...}, "samples": n, "data": {"t_s": [...], ...}}.
nlohmann::json series_to_json(const Series& series, const std::vector<int>& channels,
                              const std::vector<size_t>& rows);

// The unit of a channel from its name's suffix ("N", "m", "rad", ...).
std::string channel_unit(const std::string& channel);

// One frame as a standalone SVG document: ice white on sea blue, structures and lines
// drawn, a scale bar and the time.
std::string frame_to_svg(const Frame& frame);

// A number formatted for CSV/JSON text with full precision.
std::string format_number(double v);

}  // namespace icedem::api
