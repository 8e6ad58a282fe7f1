// Bearer tokens and job ownership: the token file's rules, the Authenticator, and the
// job API with tokens on, against a real server on a loopback port.
#include "server/auth.h"

#include <gtest/gtest.h>
#include <httplib.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "server/api_routes.h"
#include "server/http_service.h"
#include "server/job_service.h"
#include "storage/sqlite_job_store.h"
#include "support/loopback_server.h"

namespace icedem::server {
namespace {

using nlohmann::json;

const char* const kJob = R"({"type": "moored", "duration_s": 30})";

json entry(const std::string& name, const std::string& token, const std::string& role,
           int max_queued = 0) {
  json e = {{"name", name}, {"sha256", to_hex(sha256(token))}, {"role", role}};
  if (max_queued > 0) e["max_queued"] = max_queued;
  return e;
}

// A token file with users alice (quota 2) and bob, and the admin root.
std::string token_file() {
  return json{{"tokens",
               {entry("alice", "alice-secret", "user", 2), entry("bob", "bob-secret", "user"),
                entry("root", "root-secret", "admin")}}}
      .dump();
}

// ---- token file and Authenticator ----

TEST(TokenFile, RefusesBadEntriesNamingTheEntryAndField) {
  const std::string good = to_hex(sha256("x"));
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {"not json", "not valid JSON"},
      {R"({"users": []})", "{\"tokens\": [...]}"},
      {R"({"tokens": []})", "empty"},
      {R"({"tokens": [], "x": 1})", "unknown key 'x'"},
      {R"({"tokens": [{"name": "", "sha256": ")" + good + R"(", "role": "user"}]})",
       "tokens[0].name"},
      {R"({"tokens": [{"name": "a b", "sha256": ")" + good + R"(", "role": "user"}]})",
       "tokens[0].name"},
      {R"({"tokens": [{"name": "a", "sha256": "abc", "role": "user"}]})",
       "tokens[0] (\"a\").sha256"},
      {R"({"tokens": [{"name": "a", "sha256": ")" + std::string(64, 'g') +
           R"(", "role": "user"}]})",
       "tokens[0] (\"a\").sha256"},
      {R"({"tokens": [{"name": "a", "sha256": ")" + good + R"(", "role": "root"}]})",
       "tokens[0] (\"a\").role"},
      {R"({"tokens": [{"name": "a", "sha256": ")" + good +
           R"(", "role": "user", "max_queued": 0}]})",
       "tokens[0] (\"a\").max_queued"},
      {R"({"tokens": [{"name": "a", "sha256": ")" + good +
           R"(", "role": "user", "max_queued": 1.5}]})",
       "tokens[0] (\"a\").max_queued"},
      {R"({"tokens": [{"name": "a", "sha256": ")" + good + R"(", "role": "user", "token": "x"}]})",
       "tokens[0]: unknown field 'token'"},
      {R"({"tokens": [{"name": "a", "sha256": ")" + good + R"(", "role": "user"},
                      {"name": "a", "sha256": ")" +
           to_hex(sha256("y")) + R"(", "role": "user"}]})",
       "tokens[1] (\"a\").name is used by an earlier entry"},
      {R"({"tokens": [{"name": "a", "sha256": ")" + good + R"(", "role": "user"},
                      {"name": "b", "sha256": ")" +
           good + R"(", "role": "admin"}]})",
       "tokens[1] (\"b\").sha256 is the same as an earlier entry's"},
  };
  for (const Case& c : cases) {
    Result<Authenticator> a = Authenticator::FromJson(c.text);
    ASSERT_FALSE(a.ok()) << c.text;
    EXPECT_EQ(a.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(a.status().message().find(c.expected), std::string::npos)
        << c.text << " -> " << a.status().message();
  }
  Result<Authenticator> missing = Authenticator::FromFile("/nonexistent/tokens.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("/nonexistent/tokens.json"), std::string::npos);
}

TEST(Authenticator, AcceptsBearerTokensOfTheFileOnly) {
  Result<Authenticator> a = Authenticator::FromJson(token_file());
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_TRUE(a->enabled());
  EXPECT_EQ(a->size(), 3u);
  for (const char* header : {"Bearer alice-secret", "bearer alice-secret", "BEARER  alice-secret",
                             " Bearer alice-secret "}) {
    const Authentication r = a->authenticate(header);
    ASSERT_TRUE(r.principal) << header;
    EXPECT_EQ(r.principal->name, "alice");
    EXPECT_FALSE(r.principal->admin());
    EXPECT_EQ(r.principal->max_queued, 2);
  }
  const Authentication root = a->authenticate("Bearer root-secret");
  ASSERT_TRUE(root.principal);
  EXPECT_EQ(root.principal->name, "root");
  EXPECT_TRUE(root.principal->admin());
  EXPECT_EQ(root.principal->max_queued, 0);

  EXPECT_FALSE(a->authenticate("").principal);
  EXPECT_FALSE(a->authenticate("").token_presented);
  for (const char* bad : {"Bearer alice-secreT", "Bearer ", "Bearer", "Basic YWxpY2U6eA==",
                          "alice-secret", "Bearer alice-secret-and-more", "Beareralice-secret"}) {
    const Authentication r = a->authenticate(bad);
    EXPECT_FALSE(r.principal) << bad;
    EXPECT_TRUE(r.token_presented) << bad;
  }
  // The file holds digests: the digest itself is not a token.
  EXPECT_FALSE(a->authenticate("Bearer " + to_hex(sha256("alice-secret"))).principal);

  const Authenticator open;
  EXPECT_FALSE(open.enabled());
  const Authentication anyone = open.authenticate("");
  ASSERT_TRUE(anyone.principal);
  EXPECT_TRUE(anyone.principal->admin());
  EXPECT_EQ(anyone.principal->name, "");
}

TEST(Authenticator, Sha256AndFreshTokens) {
  // FIPS 180-2 test vector.
  EXPECT_EQ(to_hex(sha256("abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  std::set<std::string> seen;
  for (int k = 0; k < 20; ++k) {
    Result<std::string> t = new_token();
    ASSERT_TRUE(t.ok());
    EXPECT_EQ(t->rfind("icedem_", 0), 0u) << *t;
    EXPECT_EQ(t->size(), 7u + 43u) << *t;
    EXPECT_EQ(t->find_first_not_of("icedem_ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                   "0123456789-_"),
              std::string::npos)
        << *t;
    seen.insert(*t);
  }
  EXPECT_EQ(seen.size(), 20u);
}

TEST(Authenticator, LoopbackHosts) {
  for (const char* h : {"127.0.0.1", "127.1.2.3", "::1", "localhost"}) {
    EXPECT_TRUE(is_loopback_host(h)) << h;
  }
  for (const char* h : {"0.0.0.0", "::", "10.0.0.1", "128.0.0.1", "127.0.0", "127.0.0.1.5",
                        "127.0.0.256", "example.org", ""}) {
    EXPECT_FALSE(is_loopback_host(h)) << h;
  }
}

// ---- the API with tokens on ----

class AuthServer : public test::LoopbackServer {
 public:
  // Without `start_workers` nothing is claimed: every job stays accepted.
  explicit AuthServer(JobServiceOptions options = {}, bool start_workers = false)
      : LoopbackServer("icedem-auth", {options, {}, authenticator(), start_workers, 1}) {}

 private:
  static Authenticator authenticator() {
    auto auth = Authenticator::FromJson(token_file());
    EXPECT_TRUE(auth.ok()) << auth.status().message();
    return auth.ok() ? std::move(*auth) : Authenticator();
  }
};

json problem_of(const httplib::Result& r, int status, const std::string& slug) {
  EXPECT_TRUE(r);
  if (!r) return {};
  EXPECT_EQ(r->status, status) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
  json p = json::parse(r->body, nullptr, false);
  EXPECT_EQ(p.value("type", ""), "/problems/" + slug) << r->body;
  return p;
}

// Submits kJob as `token`'s owner; returns the job's id.
std::string submit(AuthServer& server, const std::string& token, const std::string& key = "") {
  auto c = server.client(token);
  httplib::Headers h;
  if (!key.empty()) h.emplace("Idempotency-Key", key);
  auto r = c.Post("/v1/jobs", h, kJob, "application/json");
  EXPECT_TRUE(r);
  if (!r) return "";
  EXPECT_EQ(r->status, 201) << r->body;
  return json::parse(r->body).value("id", "");
}

TEST(AuthApi, JobRoutesNeedAValidTokenAndSayHow) {
  AuthServer server;
  const std::string id = submit(server, "alice-secret");
  ASSERT_FALSE(id.empty());
  struct Route {
    std::string method, path;
  };
  const std::vector<Route> routes = {{"GET", "/v1/jobs"},
                                     {"POST", "/v1/jobs"},
                                     {"GET", "/v1/jobs/" + id},
                                     {"DELETE", "/v1/jobs/" + id},
                                     {"GET", "/v1/jobs/" + id + "/summary"},
                                     {"GET", "/v1/jobs/" + id + "/series"},
                                     {"GET", "/v1/jobs/" + id + "/frames/0.svg"},
                                     {"GET", "/metrics"}};
  for (const std::string token : {"", "wrong-secret"}) {
    auto c = server.client(token);
    for (const Route& route : routes) {
      httplib::Result r = route.method == "GET" ? c.Get(route.path.c_str())
                          : route.method == "POST"
                              ? c.Post(route.path.c_str(), kJob, "application/json")
                              : c.Delete(route.path.c_str());
      const json p = problem_of(r, 401, "unauthorized");
      ASSERT_TRUE(r);
      EXPECT_EQ(r->get_header_value("WWW-Authenticate"),
                token.empty() ? R"(Bearer realm="icedem")"
                              : R"(Bearer realm="icedem", error="invalid_token")")
          << route.method << " " << route.path;
      // The presented token is never echoed.
      EXPECT_EQ(r->body.find("wrong-secret"), std::string::npos);
    }
  }
  // Nothing was submitted or dismissed by those requests.
  ASSERT_EQ(server.store().count("").value(), 1);
  EXPECT_EQ(server.store().get(std::stoll(id)).value().status, storage::kAccepted);
  // The open routes stay open.
  auto anon = server.client();
  for (const char* path : {"/v1/health", "/v1/openapi.json", "/v1/presets", "/"}) {
    auto r = anon.Get(path);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << path;
  }
}

TEST(AuthApi, UsersSeeListAndDismissOnlyTheirOwnJobs) {
  AuthServer server;
  const std::string a1 = submit(server, "alice-secret");
  const std::string b1 = submit(server, "bob-secret");
  const std::string a2 = submit(server, "alice-secret");
  auto alice = server.client("alice-secret");
  auto bob = server.client("bob-secret");

  auto own = alice.Get(("/v1/jobs/" + a1).c_str());
  ASSERT_TRUE(own);
  ASSERT_EQ(own->status, 200);
  EXPECT_EQ(json::parse(own->body)["owner"], "alice");

  // Bob's view of alice's job is exactly that of a job that does not exist.
  auto other = bob.Get(("/v1/jobs/" + a1).c_str());
  auto absent = bob.Get("/v1/jobs/999999");
  problem_of(other, 404, "not-found");
  problem_of(absent, 404, "not-found");
  ASSERT_TRUE(other && absent);
  EXPECT_EQ(json::parse(other->body)["detail"],
            "no job " + a1);  // the same wording as for a missing id
  EXPECT_EQ(json::parse(absent->body)["detail"], "no job 999999");
  for (const std::string tail : {"/summary", "/series", "/frames/0.svg"}) {
    problem_of(bob.Get(("/v1/jobs/" + a1 + tail).c_str()), 404, "not-found");
  }
  problem_of(bob.Delete(("/v1/jobs/" + a1).c_str()), 404, "not-found");
  EXPECT_EQ(server.store().get(std::stoll(a1)).value().status, storage::kAccepted);

  // Lists hold one's own jobs only.
  auto ids_in = [](const httplib::Result& r) {
    std::vector<std::string> ids;
    EXPECT_TRUE(r && r->status == 200) << (r ? r->body : "no answer");
    if (!r || r->status != 200) return ids;
    const json list = json::parse(r->body);
    for (const auto& j : list["jobs"]) ids.push_back(j["id"]);
    return ids;
  };
  EXPECT_EQ(ids_in(alice.Get("/v1/jobs")), (std::vector<std::string>{a2, a1}));
  EXPECT_EQ(ids_in(bob.Get("/v1/jobs")), (std::vector<std::string>{b1}));
  EXPECT_EQ(ids_in(alice.Get("/v1/jobs?owner=alice")), (std::vector<std::string>{a2, a1}));
  problem_of(alice.Get("/v1/jobs?owner=bob"), 403, "forbidden");

  // The admin sees everyone's, and can filter.
  auto root = server.client("root-secret");
  EXPECT_EQ(ids_in(root.Get("/v1/jobs")), (std::vector<std::string>{a2, b1, a1}));
  EXPECT_EQ(ids_in(root.Get("/v1/jobs?owner=bob")), (std::vector<std::string>{b1}));
  problem_of(root.Get("/v1/jobs?owner=no%20such"), 400, "invalid-query");
  auto seen = root.Get(("/v1/jobs/" + b1).c_str());
  ASSERT_TRUE(seen);
  EXPECT_EQ(seen->status, 200);
  EXPECT_EQ(json::parse(seen->body)["owner"], "bob");

  // Alice dismisses her own job; the admin dismisses bob's.
  auto dismissed = alice.Delete(("/v1/jobs/" + a1).c_str());
  ASSERT_TRUE(dismissed);
  EXPECT_EQ(dismissed->status, 200) << dismissed->body;
  EXPECT_EQ(json::parse(dismissed->body)["status"], "dismissed");
  auto by_admin = root.Delete(("/v1/jobs/" + b1).c_str());
  ASSERT_TRUE(by_admin);
  EXPECT_EQ(by_admin->status, 200) << by_admin->body;
}

TEST(AuthApi, IdempotencyKeysAreEachOwnersOwn) {
  AuthServer server;
  const std::string a = submit(server, "alice-secret", "nightly-1");
  // Bob reusing the key (with another body even) neither sees alice's job nor conflicts.
  auto bob = server.client("bob-secret");
  httplib::Headers h{{"Idempotency-Key", "nightly-1"}};
  auto r = bob.Post("/v1/jobs", h, R"({"type": "moored", "duration_s": 31})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 201) << r->body;
  EXPECT_FALSE(r->has_header("Idempotent-Replayed"));
  const json job = json::parse(r->body);
  EXPECT_NE(job["id"], a);
  EXPECT_EQ(job["owner"], "bob");
  // Alice's replay still gives hers.
  auto alice = server.client("alice-secret");
  auto again = alice.Post("/v1/jobs", h, kJob, "application/json");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 201);
  EXPECT_EQ(again->get_header_value("Idempotent-Replayed"), "true");
  EXPECT_EQ(json::parse(again->body)["id"], a);
}

TEST(AuthApi, QuotaGives429WithRetryAfterWhileOthersGoOn) {
  AuthServer server;
  submit(server, "alice-secret");
  submit(server, "alice-secret");
  auto alice = server.client("alice-secret");
  auto r = alice.Post("/v1/jobs", kJob, "application/json");
  const json p = problem_of(r, 429, "quota-exceeded");
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->has_header("Retry-After"));
  EXPECT_GT(std::stoi(r->get_header_value("Retry-After")), 0);
  EXPECT_NE(p.value("detail", "").find("2 accepted or running"), std::string::npos) << p;
  // Bob is not alice.
  EXPECT_FALSE(submit(server, "bob-secret").empty());
  EXPECT_EQ(server.store().count("").value(), 3);
}

TEST(AuthApi, QueueCapHoldsUnderSixteenRacingSubmitters) {
  JobServiceOptions options;
  options.max_queue = 7;
  AuthServer server(options);
  std::atomic<int> created{0}, full{0}, other{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 16; ++t) {
    threads.emplace_back([&] {
      auto c = server.client("root-secret");  // the admin: no quota, only the cap
      for (int k = 0; k < 3; ++k) {
        auto r = c.Post("/v1/jobs", kJob, "application/json");
        // (cpp-httplib's server, with few threads, sometimes drops a connection of
        // such a burst: a transport failure is retried, it is not an answer.)
        for (int retry = 0; !r && retry < 3; ++retry)
          r = c.Post("/v1/jobs", kJob, "application/json");
        if (r && r->status == 201) {
          ++created;
        } else if (r && r->status == 503 && r->has_header("Retry-After")) {
          ++full;
        } else {
          ++other;
          ADD_FAILURE() << (r ? std::to_string(r->status) + " " + r->body
                              : "no answer: " + httplib::to_string(r.error()));
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(other.load(), 0);
  // Check-then-insert overshot here; the count inside the insert's transaction cannot.
  EXPECT_EQ(server.store().count(storage::kAccepted).value(), 7);
  EXPECT_EQ(created.load(), 7);
  EXPECT_EQ(full.load(), 16 * 3 - 7);
}

TEST(AuthApi, MetricsAreForAdmins) {
  AuthServer server;
  problem_of(server.client().Get("/metrics"), 401, "unauthorized");
  problem_of(server.client("bob-secret").Get("/metrics"), 403, "forbidden");
  auto r = server.client("root-secret").Get("/metrics");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_NE(r->body.find("icedem_jobs{state=\"accepted\"}"), std::string::npos);
}

// The status codes of `method` on the OpenAPI path template `path`.
std::set<std::string> documented_codes(const std::string& path, const std::string& method) {
  const json doc = json::parse(openapi_document());
  std::set<std::string> codes;
  for (const auto& [code, response] : doc.at("paths").at(path).at(method).at("responses").items()) {
    codes.insert(code);
  }
  return codes;
}

// What the routes answer with tokens on is in the OpenAPI document: each answer below
// is provoked for real, then looked up there.
TEST(AuthApi, TheOpenApiDocumentHasTheAnswersTokensGive) {
  AuthServer server;
  submit(server, "alice-secret");
  submit(server, "alice-secret");
  problem_of(server.client("alice-secret").Post("/v1/jobs", kJob, "application/json"), 429,
             "quota-exceeded");
  EXPECT_TRUE(documented_codes("/v1/jobs", "post").count("429"));
  problem_of(server.client("alice-secret").Get("/v1/jobs?owner=bob"), 403, "forbidden");
  EXPECT_TRUE(documented_codes("/v1/jobs", "get").count("403"));
  problem_of(server.client("bob-secret").Get("/metrics"), 403, "forbidden");
  EXPECT_TRUE(documented_codes("/metrics", "get").count("403"));
  for (const auto& [path, method] :
       std::vector<std::pair<std::string, std::string>>{{"/v1/jobs", "get"},
                                                        {"/v1/jobs", "post"},
                                                        {"/v1/jobs/{id}", "get"},
                                                        {"/v1/jobs/{id}", "delete"},
                                                        {"/v1/jobs/{id}/summary", "get"},
                                                        {"/v1/jobs/{id}/series", "get"},
                                                        {"/v1/jobs/{id}/frames/{k}.svg", "get"},
                                                        {"/metrics", "get"}}) {
    EXPECT_TRUE(documented_codes(path, method).count("401")) << method << " " << path;
  }
  // ?owner= is a parameter of the list, and it filters: the admin sees alice's 2 of 3.
  submit(server, "bob-secret");
  auto listed = server.client("root-secret").Get("/v1/jobs?owner=alice");
  ASSERT_TRUE(listed && listed->status == 200);
  EXPECT_EQ(json::parse(listed->body)["jobs"].size(), 2u);
  EXPECT_EQ(json::parse(listed->body)["jobs"][0]["owner"], "alice");
  const json doc = json::parse(openapi_document());
  bool has_owner = false;
  for (const auto& p : doc.at("paths").at("/v1/jobs").at("get").at("parameters")) {
    has_owner = has_owner || (p.at("name") == "owner" && p.at("in") == "query");
  }
  EXPECT_TRUE(has_owner);
  problem_of(server.client("root-secret").Get("/v1/jobs?owner=no%20spaces"), 400, "invalid-query");
  EXPECT_TRUE(documented_codes("/v1/jobs", "get").count("400"));
}

TEST(AuthApi, WithoutTokensJobsHaveNoOwnerAndEveryoneSeesThem) {
  // The two-argument install (tokens off): the anonymous admin.
  test::LoopbackServer server("icedem-noauth", {{}, {}, std::nullopt, false, 1});
  auto c = server.client("anything");  // ignored without tokens
  auto r = c.Post("/v1/jobs", kJob, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 201) << r->body;
  EXPECT_TRUE(json::parse(r->body)["owner"].is_null());
  auto m = c.Get("/metrics");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->status, 200);
}

}  // namespace
}  // namespace icedem::server
