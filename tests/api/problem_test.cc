#include "api/problem.h"

#include <gtest/gtest.h>

namespace icedem::api {
namespace {

TEST(Problem, SerialisesAsRfc9457WithFieldErrors) {
  Problem p = from_status(Status::InvalidArgument("must be between 0 and 1", "/ice/concentration"));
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
  EXPECT_EQ(from_status(Status::OutOfRange("x", "/a")).status, 422);
}

}  // namespace
}  // namespace icedem::api
