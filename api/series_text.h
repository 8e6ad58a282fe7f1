// A selection of a series as CSV or JSON text, written a piece at a time so that a
// caller holds a piece of the text, not the whole of it (about 2.5 times the selected
// doubles): the series route streams the pieces, series_to_csv joins them.
//
// Thread safety: one object per writer; the series is only read.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/run.h"

namespace icedem::api {

enum class SeriesFormat {
  kCsv,   // a header row of channel names, then a row per sample
  kJson,  // {"channels":[...],"units":{...},"samples":n,"data":{"t_s":[...],...}}
};

class SeriesText {
 public:
  // About this many bytes a piece (a piece ends after the value that reaches it).
  static constexpr size_t kPieceBytes = 256 * 1024;

  // REQUIRES: `series` outlives this object; `channels` and `rows` index it
  // (select_channels, select_rows).
  SeriesText(const Series& series, std::vector<int> channels, std::vector<size_t> rows,
             SeriesFormat format);

  // Replaces *out with the next piece (about kPieceBytes); false once it was the last.
  bool next(std::string* out);
  // Appends the rest of the text to *out, in one.
  void append_rest(std::string* out);

 private:
  // Appends values to *out until it holds `until` bytes or the text ends; false at
  // the end.
  bool append(std::string* out, size_t until);
  const std::string& name(size_t c) const;
  double value(size_t c, size_t k) const;
  void head(std::string* out) const;
  void csv_row(std::string* out);
  void json_value(std::string* out);

  const Series& series_;
  std::vector<int> ch_;
  std::vector<size_t> rw_;
  SeriesFormat format_;
  bool started_ = false, done_ = false, in_column_ = false;
  size_t channel_ = 0, row_ = 0;
};

}  // namespace icedem::api
