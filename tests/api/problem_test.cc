#include "api/problem.h"

#include <gtest/gtest.h>

namespace icedem::api {
namespace {

TEST(Problem, SerialisesAsRfc9457WithFieldErrors) {
  Problem p =
      from_status(Status::InvalidArgument("must be between 0 and 1", FieldId::kIceConcentration));
  const auto j = p.to_json();
  EXPECT_EQ(j.at("status"), 422);
  EXPECT_EQ(j.at("type"), "/problems/invalid-input");
  EXPECT_EQ(j.at("title"), "Invalid input");
  ASSERT_EQ(j.at("errors").size(), 1u);
  EXPECT_EQ(j.at("errors")[0].at("path"), "/ice/concentration");
  EXPECT_EQ(j.at("errors")[0].at("message"), "must be between 0 and 1");
}

TEST(Problem, NotFoundHasNoErrorsList) {
  const auto j = not_found("job 42 does not exist").to_json();
  EXPECT_EQ(j.at("status"), 404);
  EXPECT_EQ(j.at("type"), "/problems/not-found");
  EXPECT_FALSE(j.contains("errors"));
}

TEST(Problem, StatusCodesMapToHttp) {
  EXPECT_EQ(from_status(Status::NotFound("x")).status, 404);
  EXPECT_EQ(from_status(Status::Unavailable("x")).status, 503);
  EXPECT_EQ(from_status(Status::Internal("x")).status, 500);
  EXPECT_EQ(from_status(Status::OutOfRange("x", FieldId::kDurationS)).status, 422);
}

// Each refusal names its HTTP status and its slug as docs/api.md lists them.
TEST(Problem, RefusalsOfTheFrontEndAndTheTokenCheck) {
  struct Case {
    Problem p;
    int status;
    const char* type;
  };
  for (const Case& c :
       {Case{unauthorized("d"), 401, "/problems/unauthorized"},
        Case{forbidden("d"), 403, "/problems/forbidden"},
        Case{uri_too_long("d"), 414, "/problems/uri-too-long"},
        Case{misdirected_request("d"), 421, "/problems/misdirected-request"},
        Case{header_fields_too_large("d"), 431, "/problems/request-header-fields-too-large"},
        Case{over_capacity("d"), 503, "/problems/over-capacity"}}) {
    const auto j = c.p.to_json();
    EXPECT_EQ(j.at("status"), c.status) << c.type;
    EXPECT_EQ(j.at("type"), c.type);
    EXPECT_EQ(j.at("detail"), "d");
    EXPECT_FALSE(j.at("title").get<std::string>().empty()) << c.type;
  }
}

// The store's failures carry SQLite's words: the answer says what happened in ours (the
// caller logs the Status itself).
TEST(Problem, StoreAndInternalFailuresKeepLibraryTextOutOfTheAnswer) {
  const std::string sqlite_text = "cannot claim a job: database or disk is full (SQLITE_FULL)";
  for (const Status& s : {Status::Unavailable(sqlite_text), Status::Internal(sqlite_text)}) {
    const Problem p = from_status(s);
    EXPECT_EQ(p.body().find("SQLITE"), std::string::npos) << p.body();
    EXPECT_EQ(p.body().find("disk is full"), std::string::npos) << p.body();
    EXPECT_FALSE(p.detail.empty());
  }
  // Input errors are ours, with their path, and stay in the answer.
  EXPECT_NE(from_status(Status::InvalidArgument("must be > 0", FieldId::kDurationS))
                .body()
                .find("must be > 0"),
            std::string::npos);
}

TEST(Problem, BodyOfInvalidUtf8IsValidJsonNotAnException) {
  // A path echoed into a problem used to throw from dump() and abort the server.
  const Problem p = not_found(std::string("no route for /\xff\xfe"));
  EXPECT_THROW((void)p.to_json().dump(), nlohmann::json::type_error);
  std::string text;
  ASSERT_NO_THROW(text = p.body());
  const auto back = nlohmann::json::parse(text);
  EXPECT_EQ(back.at("detail"), "no route for /\xef\xbf\xbd\xef\xbf\xbd");
}

TEST(Problem, ExcerptEscapesAndBoundsClientInput) {
  EXPECT_EQ(excerpt("plain"), "plain");
  EXPECT_EQ(excerpt(std::string("a\xff\"b\\\n", 6)), "a\\xff\\x22b\\x5c\\x0a");
  const std::string big(7 << 20, 'k');
  const std::string e = excerpt(big, 16);
  EXPECT_EQ(e, std::string(16, 'k') + "... (7340032 bytes)");
  // The excerpt is itself valid, printable ASCII whatever the input.
  std::string all;
  for (int c = 0; c < 256; ++c) all += static_cast<char>(c);
  for (char c : excerpt(all, 256)) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << int(c);
}

}  // namespace
}  // namespace icedem::api
