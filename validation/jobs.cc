#include "validation/jobs.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <iomanip>
#include <mutex>
#include <thread>

#include "api/problem.h"
#include "api/scenario_json.h"

namespace icedem::validation {

namespace {

// Progress of one job on stderr, serialised with the other workers' lines.
class JobProgress : public RunObserver {
 public:
  JobProgress(std::ostream& err, std::mutex& mu, std::string name, std::string prefix)
      : err_(err), mu_(mu), name_(std::move(name)), prefix_(std::move(prefix)) {}
  bool on_progress(double fraction, const std::string&) override {
    const int percent = static_cast<int>(fraction * 100);
    if (percent >= next_ && percent < 100) {
      std::lock_guard<std::mutex> lock(mu_);
      err_ << prefix_ << ": " << name_ << " " << percent << "%" << std::endl;
      next_ = percent - percent % 25 + 25;
    }
    return true;
  }

 private:
  std::ostream& err_;
  std::mutex& mu_;
  std::string name_;
  std::string prefix_;
  int next_ = 25;
};

}  // namespace

std::vector<JobOutcome> run_jobs(const std::vector<Job>& jobs, std::ostream& err, unsigned threads,
                                 const std::string& prefix) {
  std::vector<JobOutcome> outcomes(jobs.size());
  std::vector<size_t> order(jobs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return jobs[a].cost > jobs[b].cost; });
  std::atomic<size_t> next{0}, done{0};
  std::mutex mu;
  auto worker = [&] {
    for (;;) {
      const size_t k = next.fetch_add(1);
      if (k >= order.size()) return;
      const size_t i = order[k];
      JobOutcome& o = outcomes[i];
      const api::ParsedScenario parsed = api::parse_scenario(jobs[i].request);
      if (!parsed.ok()) {
        o.error = api::invalid_scenario_problem(parsed.errors).to_string();
      } else {
        o.scenario = parsed.scenario;
        {
          std::lock_guard<std::mutex> lock(mu);
          err << prefix << ": start " << jobs[i].name << std::endl;
        }
        JobProgress progress(err, mu, jobs[i].name, prefix);
        const auto start = std::chrono::steady_clock::now();
        o.result.emplace(run_scenario(parsed.scenario, &progress));
        o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (!o.result->ok()) o.error = o.result->status().ToString();
      }
      std::lock_guard<std::mutex> lock(mu);
      err << prefix << ": [" << ++done << "/" << jobs.size() << "] " << jobs[i].name
          << (o.error.empty() ? " done" : " FAILED: " + o.error) << " (" << std::fixed
          << std::setprecision(1) << o.wall_s << " s)" << std::endl;
    }
  };
  const size_t wanted = threads > 0 ? threads : std::thread::hardware_concurrency();
  const size_t count = std::max<size_t>(1, std::min<size_t>(wanted, jobs.size()));
  std::vector<std::thread> pool;
  for (size_t t = 0; t < count; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  return outcomes;
}

}  // namespace icedem::validation
