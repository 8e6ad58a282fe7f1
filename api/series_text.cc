#include "api/series_text.h"

#include <nlohmann/json.hpp>
#include <utility>

#include "api/problem.h"
#include "api/result_json.h"

namespace icedem::api {

using nlohmann::json;

SeriesText::SeriesText(const Series& series, std::vector<int> channels, std::vector<size_t> rows,
                       SeriesFormat format)
    : series_(series), ch_(std::move(channels)), rw_(std::move(rows)), format_(format) {}

bool SeriesText::next(std::string* out) {
  out->clear();
  return append(out, kPieceBytes);
}

void SeriesText::append_rest(std::string* out) {
  append(out, std::string::npos);
}

bool SeriesText::append(std::string* out, size_t until) {
  if (!started_) {
    started_ = true;
    head(out);
  }
  while (out->size() < until && !done_) {
    if (format_ == SeriesFormat::kCsv) {
      csv_row(out);
    } else {
      json_value(out);
    }
  }
  return !done_;
}

const std::string& SeriesText::name(size_t c) const {
  return series_.channels[static_cast<size_t>(ch_[c])];
}

double SeriesText::value(size_t c, size_t k) const {
  return series_.columns[static_cast<size_t>(ch_[c])][rw_[k]];
}

void SeriesText::head(std::string* out) const {
  if (format_ == SeriesFormat::kCsv) {
    for (size_t c = 0; c < ch_.size(); ++c) {
      if (c) *out += ',';
      *out += name(c);
    }
    *out += '\n';
    return;
  }
  json names = json::array(), units = json::object();
  for (size_t c = 0; c < ch_.size(); ++c) {
    names.push_back(name(c));
    units[name(c)] = channel_unit(name(c));
  }
  *out += "{\"channels\":";
  *out += dump_json(names);
  *out += ",\"units\":";
  *out += dump_json(units);
  *out += ",\"samples\":";
  *out += std::to_string(rw_.size());
  *out += ",\"data\":{";
}

void SeriesText::csv_row(std::string* out) {
  if (row_ == rw_.size()) {
    done_ = true;
    return;
  }
  for (size_t c = 0; c < ch_.size(); ++c) {
    if (c) *out += ',';
    *out += format_number(value(c, row_));
  }
  *out += '\n';
  ++row_;
}

// JSON is column by column: "name":[v,v,...] for each channel, then "}}".
void SeriesText::json_value(std::string* out) {
  if (channel_ == ch_.size()) {
    *out += "}}";
    done_ = true;
    return;
  }
  if (row_ == 0 && !in_column_) {
    if (channel_) *out += ',';
    *out += dump_json(json(name(channel_)));
    *out += ":[";
    in_column_ = true;
  }
  if (row_ < rw_.size()) {
    if (row_) *out += ',';
    *out += format_number(value(channel_, row_));
    ++row_;
    return;
  }
  *out += ']';
  in_column_ = false;
  row_ = 0;
  ++channel_;
}

}  // namespace icedem::api
