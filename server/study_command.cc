#include "server/study_command.h"

#include <charconv>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "api/result_json.h"
#include "api/study_json.h"
#include "api/study_results.h"
#include "core/run.h"
#include "server/command_args.h"
#include "server/cost_check.h"
#include "validation/jobs.h"

namespace icedem::server {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

bool write_file(const fs::path& path, const std::string& content, std::ostream& err) {
  return write_output("study", path, content, err);
}

// A file name from a field pointer: "/ice/thickness_m" -> "ice_thickness_m".
std::string slug(const std::string& pointer) {
  std::string out;
  for (char c : pointer) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (keep) {
      out += c;
    } else if (!out.empty() && out.back() != '_') {
      out += '_';
    }
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out.empty() ? "field" : out;
}

std::string number(const json& v) {
  if (!v.is_number()) return "-";
  std::ostringstream s;
  s << std::setprecision(4) << v.get<double>();
  return s.str();
}

}  // namespace

int study_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::string path, out_dir;
  bool no_limits = false;
  unsigned threads = 0;
  std::string threads_text;
  bool threads_given = false;
  CommandArgs options("study");
  options.flag("--no-limits", &no_limits);
  options.value("--out", "a value", &out_dir);
  options.value("--threads", "a value", &threads_text, &threads_given);
  options.input(&path);
  if (!options.parse(args, err)) return 2;
  if (threads_given) {
    const char* end_text = threads_text.data() + threads_text.size();
    const auto [end, ec] = std::from_chars(threads_text.data(), end_text, threads);
    if (ec != std::errc{} || end != end_text || threads < 1 || threads > 256) {
      err << "icedem study: --threads must be a whole number in [1, 256]\n";
      return 2;
    }
  }
  api::ParsedStudy study;
  if (!read_parsed("study", "study", path, api::parse_study_body, api::study_problem, &study,
                   err)) {
    return 2;
  }
  if (out_dir.empty()) out_dir = default_out_dir(path, "icedem-study");
  std::vector<validation::Job> jobs;
  for (const api::StudyJobSpec& j : study.jobs) {
    if (!no_limits) {
      if (auto costly = check_cost(j.scenario, CostLimits{})) {
        err << "point " << j.point << " (seed " << j.seed << "): " << costly->to_string()
            << "\nicedem study: --no-limits runs it anyway\n";
        return 2;
      }
    }
    Result<CostEstimate> cost = estimate_cost(j.scenario);
    validation::Job job;
    job.name = "point " + std::to_string(j.point) + " seed " + std::to_string(j.seed);
    job.request = j.resolved;
    job.cost = cost.ok() ? cost->floe_steps : 1.0;
    jobs.push_back(std::move(job));
  }
  std::error_code ec;
  fs::create_directories(fs::path(out_dir) / "plots", ec);
  if (ec) {
    err << "icedem study: cannot create " << out_dir << ": " << ec.message() << "\n";
    return 1;
  }
  if (!write_file(fs::path(out_dir) / "study.json", study.resolved.dump(2) + "\n", err)) return 1;

  const auto start = std::chrono::steady_clock::now();
  const std::vector<validation::JobOutcome> outcomes =
      validation::run_jobs(jobs, err, threads, "study");
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<api::StudyJobOutcome> results;
  int failed = 0;
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    const api::StudyJobSpec& spec = study.jobs[k];
    api::StudyJobOutcome o;
    o.job_id = static_cast<int64_t>(k + 1);
    o.point = spec.point;
    o.seed = spec.seed;
    o.duration_s = spec.scenario.duration_s;
    if (outcomes[k].ok()) {
      o.status = "successful";
      o.summary =
          api::summary_to_json(outcomes[k].run().summary, spec.scenario.type, outcomes[k].wall_s);
    } else {
      o.status = "failed";
      ++failed;
      err << "icedem study: " << jobs[k].name
          << " failed: " << (outcomes[k].error.empty() ? "the run failed" : outcomes[k].error)
          << "\n";
    }
    results.push_back(std::move(o));
  }
  const json table = api::study_results_json(study.resolved, results);
  bool ok = write_file(fs::path(out_dir) / "results.json", table.dump(2) + "\n", err) &&
            write_file(fs::path(out_dir) / "results.csv", api::study_results_csv(table), err);

  // report.md: the table in short (each channel's mean, range and return level per
  // point) and a plot per varied field and channel.
  std::ostringstream md;
  md << "# " << (study.name.empty() ? std::string("Study") : study.name) << "\n\n"
     << study.jobs.size() << " runs (" << study.points.size() << " points x " << study.seeds.size()
     << " seeds), exposure " << study.exposure_s
     << " s; every figure is over the seeds' run maxima (docs/studies.md).\n\n";
  for (const json& channel : table["channels"]) {
    const std::string c = channel.get<std::string>();
    md << "## " << c << "\n\n|";
    for (const std::string& f : study.fields) md << " " << f << " |";
    md << " mean | min | max | return level |\n|";
    for (std::size_t k = 0; k < study.fields.size() + 4; ++k) md << "---|";
    md << "\n";
    for (const json& row : table["rows"]) {
      md << "|";
      for (const std::string& f : study.fields) {
        md << " " << (row["point"].contains(f) ? row["point"][f].dump() : "") << " |";
      }
      const json& s = row["stats"][c];
      md << " " << number(s["mean"]) << " | " << number(s["min"]) << " | " << number(s["max"])
         << " | " << number(s["return_level"]) << " |\n";
    }
    md << "\n";
    for (const std::string& f : study.fields) {
      Result<std::string> svg = api::study_plot_svg(study.resolved, table, f, c);
      if (!svg.ok()) continue;  // a field with no numeric values
      const std::string name = slug(f) + "-" + c + ".svg";
      ok = ok && write_file(fs::path(out_dir) / "plots" / name, *svg, err);
      md << "![" << c << " against " << f << "](plots/" << name << ")\n\n";
    }
  }
  ok = ok && write_file(fs::path(out_dir) / "report.md", md.str(), err);
  if (!ok) return 1;
  out << "wrote " << out_dir
      << "/{study.json,results.json,results.csv,report.md,plots/}: " << study.jobs.size()
      << " runs in " << std::fixed << std::setprecision(1) << wall << " s"
      << (failed ? ", " + std::to_string(failed) + " failed" : std::string()) << "\n";
  return failed ? 1 : 0;
}

}  // namespace icedem::server
