// Requests the job-store suites build: a job, a job of a submitter, a small result, a
// study of `points` x `seeds` jobs.
#pragma once

#include <string>

#include "storage/job_store.h"
#include "support/store_time.h"

namespace icedem::test {

inline storage::NewJob new_job(const std::string& scenario, const std::string& key = "",
                               const std::string& hash = "") {
  storage::NewJob j;
  j.scenario_json = scenario;
  j.idempotency_key = key;
  j.request_hash = hash;
  j.created = at(0);
  return j;
}

inline storage::JobResult small_result() {
  storage::JobResult r;
  r.summary_json = R"({"peak_load_N":12.5})";
  r.series = {{"t_s", {0.0, 0.5, 1.0}}, {"load_N", {1.0, -2.0, 3.25}}};
  r.frames_svg = {"<svg>0</svg>", "<svg>1</svg>"};
  return r;
}

inline storage::NewJob by(const std::string& submitter, const std::string& key = "",
                          const std::string& hash = "") {
  storage::NewJob j = new_job("{}", key, hash);
  j.submitted_by = submitter;
  return j;
}

inline storage::NewStudy new_study(int points, int seeds, const std::string& key = "",
                                   const std::string& hash = "") {
  storage::NewStudy st;
  st.name = "sweep";
  st.tags_json = R"(["table3","c"])";
  st.request_json = R"({"axes":[]})";
  st.created = at(1);
  st.idempotency_key = key;
  st.request_hash = hash;
  for (int p = 0; p < points; ++p) {
    for (int k = 0; k < seeds; ++k) {
      st.jobs.push_back(
          {"{\"point\":" + std::to_string(p) + ",\"seed\":" + std::to_string(k) + "}", p});
    }
  }
  return st;
}

}  // namespace icedem::test
