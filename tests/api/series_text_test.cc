// A series written a piece at a time (api/series_text.h): the pieces join to the
// whole text, each holds about kPieceBytes, and the JSON holds what series_to_json does.
#include "api/series_text.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "api/result_json.h"

namespace icedem::api {
namespace {

// `rows` samples of t_s = k/8 (exact in binary), a load and an offset.
Series long_series(size_t rows) {
  Series s;
  s.channels = {"t_s", "ice_global_n", "offset_x_m"};
  s.columns.assign(3, {});
  for (size_t k = 0; k < rows; ++k) {
    const double t = static_cast<double>(k) / 8.0;
    s.columns[0].push_back(t);
    s.columns[1].push_back(1.0e6 + t);
    s.columns[2].push_back(0.1 * t);
  }
  return s;
}

// Every piece of the text, in order.
std::vector<std::string> pieces(const Series& s, SeriesFormat format) {
  SeriesText text(s, *select_channels(s, {}), *select_rows(s, {}), format);
  std::vector<std::string> out;
  std::string piece;
  bool more = true;
  while (more) {
    more = text.next(&piece);
    out.push_back(piece);
  }
  return out;
}

std::string joined(const std::vector<std::string>& parts) {
  std::string all;
  for (const std::string& p : parts) all += p;
  return all;
}

TEST(SeriesText, PiecesHoldAboutAPieceAndJoinToTheWholeCsv) {
  // 60,000 rows of about 40 bytes: some 9 pieces.
  const Series s = long_series(60000);
  const std::vector<std::string> parts = pieces(s, SeriesFormat::kCsv);
  ASSERT_GT(parts.size(), 3u);
  // A piece ends with the row that reaches kPieceBytes: no more than one row over.
  const size_t kLongestRowBytes = 3 * 24 + 3;  // three %.17g numbers, two commas, \n
  for (size_t k = 0; k + 1 < parts.size(); ++k) {
    EXPECT_GE(parts[k].size(), SeriesText::kPieceBytes) << k;
    EXPECT_LE(parts[k].size(), SeriesText::kPieceBytes + kLongestRowBytes) << k;
  }
  EXPECT_LE(parts.back().size(), SeriesText::kPieceBytes + kLongestRowBytes);
  const std::string csv = joined(parts);
  EXPECT_EQ(csv, series_to_csv(s, *select_channels(s, {}), *select_rows(s, {})));
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,ice_global_n,offset_x_m");
  size_t n = 0;
  while (std::getline(in, line)) ++n;
  EXPECT_EQ(n, 60000u);
}

TEST(SeriesText, JsonHoldsTheNumbersOfSeriesToJson) {
  const Series s = long_series(30000);
  const std::vector<std::string> parts = pieces(s, SeriesFormat::kJson);
  ASSERT_GT(parts.size(), 2u);
  const nlohmann::json doc = nlohmann::json::parse(joined(parts));
  // %.17g reads back to the same double: the parsed text equals the json built whole.
  EXPECT_EQ(doc, series_to_json(s, *select_channels(s, {}), *select_rows(s, {})));
  EXPECT_EQ(doc["units"]["offset_x_m"], "m");
  EXPECT_EQ(doc["data"]["t_s"][29999], 29999.0 / 8.0);
}

TEST(SeriesText, NoRowsGiveTheHeadAndEmptyColumns) {
  const Series s = long_series(0);
  const std::vector<std::string> csv = pieces(s, SeriesFormat::kCsv);
  ASSERT_EQ(csv.size(), 1u);
  EXPECT_EQ(csv[0], "t_s,ice_global_n,offset_x_m\n");
  const std::vector<std::string> json = pieces(s, SeriesFormat::kJson);
  ASSERT_EQ(json.size(), 1u);
  const nlohmann::json doc = nlohmann::json::parse(json[0]);
  EXPECT_EQ(doc["samples"], 0);
  EXPECT_EQ(doc["data"]["ice_global_n"], nlohmann::json::array());
}

}  // namespace
}  // namespace icedem::api
