// store_common's record readers against its column lists: each member of a record
// reads the column of its own name, whatever order the list has. The row here answers
// a text column with the column's name and a number column with 100 + its index, so a
// reader out of step with its list reads a wrong name or number.
#include "storage/store_common.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace icedem::storage::common {
namespace {

constexpr int64_t kFirstNumber = 100;

// The words of `text` between `sep`s, spaces around them trimmed.
std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> words;
  std::istringstream in(text);
  std::string word;
  while (std::getline(in, word, sep)) {
    word.erase(0, word.find_first_not_of(' '));
    word.erase(word.find_last_not_of(' ') + 1);
    if (!word.empty()) words.push_back(word);
  }
  return words;
}

// A result row of the columns `list` names; the columns in `nulls` are NULL.
class NamedRow {
 public:
  explicit NamedRow(const std::string& list, std::set<std::string> nulls = {})
      : names_(split(list, ',')), nulls_(std::move(nulls)) {}

  bool is_null(int col) const { return nulls_.count(name(col)) > 0; }
  std::string text(int col) const { return is_null(col) ? "" : name(col); }
  int64_t int64(int col) const { return is_null(col) ? 0 : kFirstNumber + col; }
  // A quarter more than the column's number: a real column read as an integer (which
  // would truncate a stored progress) does not read as the number it should.
  double real(int col) const { return is_null(col) ? 0.0 : static_cast<double>(int64(col)) + 0.25; }

  // How many of the columns have been read (each once or more).
  size_t columns_read() const { return read_.size(); }
  size_t columns() const { return names_.size(); }

  // What a number column `name` reads as.
  int64_t number(const std::string& column) const {
    for (size_t i = 0; i < names_.size(); ++i) {
      if (names_[i] == column) return kFirstNumber + static_cast<int64_t>(i);
    }
    ADD_FAILURE() << "no column " << column;
    return -1;
  }

 private:
  std::string name(int col) const {
    read_.insert(col);
    EXPECT_GE(col, 0);
    EXPECT_LT(col, static_cast<int>(names_.size())) << "the reader reads past the list";
    return col >= 0 && col < static_cast<int>(names_.size()) ? names_[static_cast<size_t>(col)]
                                                             : std::string();
  }

  std::vector<std::string> names_;
  std::set<std::string> nulls_;
  mutable std::set<int> read_;
};

// The members read, against the columns they stand for (names split at spaces, in the
// members' order): a text member holds its column's name, a number member its column's
// number, and every column of the list is read.
void expect_read(const NamedRow& row, const std::string& text_columns,
                 const std::vector<std::string>& texts, const std::string& number_columns,
                 const std::vector<int64_t>& numbers) {
  const std::vector<std::string> text_names = split(text_columns, ' ');
  ASSERT_EQ(text_names.size(), texts.size());
  for (size_t i = 0; i < texts.size(); ++i) EXPECT_EQ(texts[i], text_names[i]);
  const std::vector<std::string> number_names = split(number_columns, ' ');
  ASSERT_EQ(number_names.size(), numbers.size());
  for (size_t i = 0; i < numbers.size(); ++i) {
    EXPECT_EQ(numbers[i], row.number(number_names[i])) << number_names[i];
  }
  EXPECT_EQ(row.columns_read(), row.columns()) << "a column of the list is not read";
}

TEST(StoreCommon, ReadJobReadsEachMemberFromTheColumnOfItsName) {
  const NamedRow row(kJobColumns);
  const JobRecord j = read_job(row);
  EXPECT_DOUBLE_EQ(j.progress, static_cast<double>(row.number("progress")) + 0.25);
  expect_read(row,
              "status message created started finished scenario_json problem_json lease_owner "
              "submitted_by name tags_json",
              {j.status, j.message, j.created, j.started, j.finished, j.scenario_json,
               j.problem_json, j.lease_owner, j.submitted_by, j.name, j.tags_json},
              "id attempts study_id study_point", {j.id, j.attempts, j.study_id, j.study_point});
}

TEST(StoreCommon, AJobOfNoStudyReadsStudyZeroAndPointMinusOne) {
  // job_store.h: 0 and -1 for a job that is not a study's (both columns NULL).
  const JobRecord j = read_job(NamedRow(kJobColumns, {"study_id", "study_point"}));
  EXPECT_EQ(j.study_id, 0);
  EXPECT_EQ(j.study_point, -1);
}

TEST(StoreCommon, ReadStudyReadsEachMemberFromTheColumnOfItsName) {
  const NamedRow row(kStudyColumns);
  const StudyRecord s = read_study(row);
  expect_read(row, "name tags_json request_json created submitted_by",
              {s.name, s.tags_json, s.request_json, s.created, s.submitted_by}, "id jobs",
              {s.id, s.jobs});
}

TEST(StoreCommon, ReadStudyJobReadsEachMemberFromTheColumnOfItsName) {
  const NamedRow row(kStudyJobColumns);
  const StudyJobRow r = read_study_job(row);
  EXPECT_DOUBLE_EQ(r.progress, static_cast<double>(row.number("progress")) + 0.25);
  expect_read(row, "status started finished", {r.status, r.started, r.finished}, "id study_point",
              {r.job_id, r.point});
}

}  // namespace
}  // namespace icedem::storage::common
