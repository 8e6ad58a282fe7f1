#include "server/run_command.h"

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <new>
#include <optional>
#include <sstream>

#include "api/presets.h"
#include "api/result_json.h"
#include "api/scenario_json.h"
#include "core/run.h"
#include "core/threads/thread_pool.h"
#include "server/command_args.h"
#include "server/cost_check.h"

namespace icedem::server {

namespace {

namespace fs = std::filesystem;

// Progress on stderr: a bar with an ETA on a terminal, plain percentage lines otherwise.
class ProgressPrinter : public RunObserver {
 public:
  ProgressPrinter(std::ostream& err, bool terminal) : err_(err), terminal_(terminal) {}
  bool on_progress(double fraction, const std::string& message) override {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (terminal_) {
      const int width = 40;
      const int filled = static_cast<int>(fraction * width);
      std::ostringstream line;
      line << "\r[" << std::string(static_cast<size_t>(filled), '#')
           << std::string(static_cast<size_t>(width - filled), '.') << "] " << std::setw(3)
           << static_cast<int>(fraction * 100) << "% " << message;
      if (fraction > 0.0) {
        line << "  ETA " << static_cast<int>(std::round(elapsed * (1.0 - fraction) / fraction))
             << " s   ";
      }
      err_ << line.str() << std::flush;
    } else {
      const int percent = static_cast<int>(fraction * 100);
      if (percent >= next_percent_) {
        err_ << "progress " << percent << "% (" << message << ", " << std::fixed
             << std::setprecision(1) << elapsed << " s)" << std::endl;
        next_percent_ = percent - percent % 10 + 10;
      }
    }
    return true;
  }
  void done() {
    if (terminal_) err_ << "\n";
  }

 private:
  std::ostream& err_;
  bool terminal_;
  int next_percent_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

bool write_file(const fs::path& path, const std::string& content, std::ostream& err) {
  return write_output("run", path, content, err);
}

}  // namespace

int run_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::string scenario_path;
  std::string out_dir;
  bool no_limits = false;
  bool estimate_only = false;
  CommandArgs options("run");
  options.flag("--no-limits", &no_limits);
  options.flag("--estimate", &estimate_only);
  options.value("--out", "a directory", &out_dir);
  std::string threads_text;
  bool threads_given = false;
  options.value("--threads", "a whole number", &threads_text, &threads_given);
  options.input(&scenario_path);
  if (!options.parse(args, err)) return 2;
  std::optional<int> threads;  // --threads: overrides numerics.threads
  if (threads_given) {
    int n = 0;
    const auto [end, ec] =
        std::from_chars(threads_text.data(), threads_text.data() + threads_text.size(), n);
    if (ec != std::errc{} || end != threads_text.data() + threads_text.size() || n < 1 ||
        n > api::limits::kMaxThreads) {
      err << "icedem run: --threads must be a whole number in [1, " << api::limits::kMaxThreads
          << "]\n";
      return 2;
    }
    threads = n;
  }
  api::ParsedScenario parsed;
  if (!read_parsed("run", "scenario", scenario_path, api::parse_scenario_body,
                   api::scenario_problem, &parsed, err)) {
    return 2;
  }
  if (out_dir.empty()) out_dir = default_out_dir(scenario_path, "icedem-run");

  if (estimate_only) {
    Result<CostEstimate> e = estimate_cost(parsed.scenario);
    if (!e.ok()) {
      err << api::from_status(e.status()).to_string() << "\n";
      return 2;
    }
    const nlohmann::json j = {{"floes", e->floes},
                              {"time_step_s", e->time_step_s},
                              {"steps", e->steps},
                              {"floe_steps", e->floe_steps},
                              {"series_channels", e->series_channels},
                              {"series_samples", e->series_samples},
                              {"series_bytes", e->series_bytes},
                              {"frames", e->frames},
                              {"frame_bytes", e->frame_bytes},
                              {"memory_bytes", e->memory_bytes}};
    out << api::dump_json(j, 2) << "\n";
    return 0;
  }
  // The service's default cost limits guard a local run too (a scenario that would
  // fill the memory or the disk); --no-limits is for a user who means it.
  if (!no_limits) {
    if (auto costly = check_cost(parsed.scenario, CostLimits{})) {
      err << costly->to_string() << "\nicedem run: --no-limits runs it anyway\n";
      return 2;
    }
  }

  std::error_code ec;
  fs::create_directories(fs::path(out_dir) / "frames", ec);
  if (ec) {
    err << "icedem run: cannot create " << out_dir << ": " << ec.message() << "\n";
    return 1;
  }
  if (!write_file(fs::path(out_dir) / "scenario.json", parsed.resolved.dump(2) + "\n", err)) {
    return 1;
  }

  ProgressPrinter progress(err, isatty(STDERR_FILENO) == 1);
  const auto start = std::chrono::steady_clock::now();
  // With --no-limits a run may ask for more memory than the machine has: say so
  // instead of terminating (the service never gets here, its estimate refuses first).
  std::optional<Result<RunResult>> run;
  try {
    // The thread count changes no bit of the result, only how soon it comes.
    ThreadPool pool(static_cast<size_t>(threads.value_or(parsed.scenario.numerics.threads)));
    run.emplace(run_scenario(parsed.scenario, &progress, &pool));
  } catch (const std::bad_alloc&) {
    progress.done();
    err << "icedem run: out of memory: the run needs more memory than this machine gives it"
           " (`icedem run --estimate` prints what it would need)\n";
    return 1;
  }
  Result<RunResult>& result = *run;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.done();
  if (!result.ok()) {
    err << api::from_status(result.status()).to_string() << "\n";
    return 1;
  }
  const nlohmann::json summary = api::summary_to_json(result->summary, parsed.scenario.type, wall);
  const api::SeriesQuery all;
  const auto channels = api::select_channels(result->series, all);
  const auto rows = api::select_rows(result->series, all);
  bool ok = write_file(fs::path(out_dir) / "summary.json", summary.dump(2) + "\n", err) &&
            write_file(fs::path(out_dir) / "series.csv",
                       api::series_to_csv(result->series, *channels, *rows), err);
  for (size_t k = 0; ok && k < result->frames.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03zu.svg", k);
    ok = write_file(fs::path(out_dir) / "frames" / name, api::frame_to_svg(result->frames[k]), err);
  }
  if (!ok) return 1;
  for (const auto& w : result->warnings) err << "icedem run: warning: " << w << "\n";
  out << "wrote " << out_dir << "/{summary.json,series.csv,scenario.json,frames/} in " << std::fixed
      << std::setprecision(2) << wall << " s\n";
  return 0;
}

int presets_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.size() <= 1) {
    for (const auto& p : api::preset_list()) {
      out << std::left << std::setw(8) << p.name << " " << std::setw(7) << p.type << " "
          << p.description << "\n";
    }
    return 0;
  }
  const std::string& name = args[1];
  const nlohmann::json* doc = api::find_preset(name);
  if (doc == nullptr) {
    err << "icedem presets: no preset named '" << name << "' (see icedem presets)\n";
    return 2;
  }
  const api::ParsedScenario parsed =
      api::parse_scenario({{"type", (*doc)["type"]}, {"preset", name}});
  if (!parsed.ok()) {
    err << api::invalid_scenario_problem(parsed.errors).to_string() << "\n";
    return 1;
  }
  out << parsed.resolved.dump(2) << "\n";
  return 0;
}

}  // namespace icedem::server
