// Poison jobs, on every backend: a job whose process died each time it ran is
// failed after max_attempts claims instead of being requeued for ever, and a graceful
// stop (release) puts its jobs back without counting the claim.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "support/store_backends.h"
#include "support/store_time.h"

namespace icedem::storage {
namespace {

using test::at;

using PoisonJobs = test::JobStoreSuite;

TEST_P(PoisonJobs, AJobWhoseProcessDiedMaxAttemptsTimesIsFailedAtStartUp) {
  const int64_t poison = create();
  const int64_t other = create();
  // Three processes each claim the job and die (the next start requeues it).
  for (int k = 1; k <= 3; ++k) {
    const std::string owner = "process-" + std::to_string(k);
    ASSERT_EQ(claim(owner).id, poison);
    EXPECT_EQ(get(poison).attempts, k);
    reopen();  // the process is gone
    auto n = store_->requeue_abandoned("process-" + std::to_string(k + 1), at(100), 3);
    ASSERT_TRUE(n.ok()) << n.status().message();
    if (k < 3) {
      EXPECT_EQ(*n, 1);
      EXPECT_EQ(get(poison).status, kAccepted);
    } else {
      EXPECT_EQ(*n, 0);  // failed, not requeued
    }
  }
  const JobRecord j = get(poison);
  EXPECT_EQ(j.status, kFailed);
  EXPECT_NE(j.message.find("3 attempts"), std::string::npos) << j.message;
  EXPECT_EQ(j.lease_owner, "");
  EXPECT_EQ(j.finished, at(100));
  const nlohmann::json problem = nlohmann::json::parse(j.problem_json, nullptr, false);
  ASSERT_TRUE(problem.is_object()) << j.problem_json;
  EXPECT_EQ(problem["type"], "/problems/attempts-exhausted");
  EXPECT_EQ(problem["status"], 500);
  EXPECT_NE(problem["detail"].get<std::string>().find("3 attempts"), std::string::npos);
  // The queue goes on behind it.
  EXPECT_EQ(claim("process-4").id, other);
}

TEST_P(PoisonJobs, ExpiredLeasesCountTooAndZeroMeansNoLimit) {
  const int64_t id = create();
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(claim("p").id, id);
    auto n = store_->requeue_expired(at(4000), 0);  // no limit: always requeued
    ASSERT_TRUE(n.ok());
    EXPECT_EQ(*n, 1);
  }
  EXPECT_EQ(get(id).attempts, 5);
  ASSERT_EQ(claim("p").id, id);
  auto n = store_->requeue_expired(at(4000), 6);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(*n, 0);
  EXPECT_EQ(get(id).status, kFailed);
  EXPECT_NE(get(id).message.find("6 attempts"), std::string::npos);
  EXPECT_EQ(store_->requeue_expired(at(4000), -1).status().code(), StatusCode::kInvalidArgument);
}

TEST_P(PoisonJobs, ReleaseRequeuesTheOwnersRunningJobsWithoutCountingTheClaim) {
  const int64_t mine = create();
  const int64_t theirs = create();
  const int64_t queued = create();
  ASSERT_EQ(claim("me").id, mine);
  ASSERT_EQ(claim("them").id, theirs);
  auto n = store_->release("me");
  ASSERT_TRUE(n.ok()) << n.status().message();
  EXPECT_EQ(*n, 1);
  expect_back_in_queue(mine, 0);
  EXPECT_EQ(get(theirs).status, kRunning);
  EXPECT_EQ(get(queued).status, kAccepted);
  // Stopping many times never brings a job to its limit.
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(claim("me").id, mine);
    ASSERT_TRUE(store_->release("me").ok());
  }
  EXPECT_EQ(get(mine).attempts, 0);
  auto none = store_->requeue_abandoned("me", at(100), 2);
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(get(mine).status, kAccepted);
  EXPECT_EQ(get(theirs).status, kAccepted);  // "them" is dead: one attempt, under 2
  EXPECT_EQ(store_->release("").status().code(), StatusCode::kInvalidArgument);
}

INSTANTIATE_TEST_SUITE_P(Backends, PoisonJobs,
                         ::testing::Values(test::Backend::kSqlite, test::Backend::kPostgres),
                         test::backend_name);

}  // namespace
}  // namespace icedem::storage
