// `icedem validate`: argument parsing and output over the validation library
// (validation/report.h); the cases, numbers and report are the library's.
#include "server/validate_command.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <thread>

#include "server/command_args.h"
#include "validation/references.h"
#include "validation/report.h"

namespace icedem::server {

namespace fs = std::filesystem;

int validate_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  bool quick = false, list = false;
  std::string out_dir = "validation-report";
  CommandArgs options("validate");
  options.flag("--quick", &quick);
  options.flag("--list-references", &list);
  options.value("--out", "a directory", &out_dir);
  if (!options.parse(args, err)) return 2;
  if (list) {
    // The reference numbers, bands and tolerances, and nothing run.
    out << validation::references_json().dump(2) << "\n";
    return 0;
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    err << "icedem validate: cannot create " << out_dir << ": " << ec.message() << "\n";
    return 1;
  }

  const validation::JobPlan plan = validation::validation_jobs(quick);
  err << "validate: " << plan.jobs.size() << " runs" << (quick ? " (--quick)" : "") << " on "
      << std::max(1u, std::thread::hardware_concurrency()) << " threads" << std::endl;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<validation::JobOutcome> outcomes = validation::run_jobs(plan.jobs, err);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const validation::ValidationReport rep = validation::build_report(plan, outcomes, quick);

  bool ok = true;
  auto write = [&](const std::string& name, const std::string& content) {
    if (!write_output("validate", fs::path(out_dir) / name, content, err)) ok = false;
  };
  write("report.md", rep.markdown);
  write("report.json", rep.doc.dump(2) + "\n");
  for (const auto& [name, content] : rep.files) write(name, content);
  if (!ok) return 1;

  out << "wrote " << out_dir << "/report.md, report.json and " << rep.files.size() << " plots in "
      << std::fixed << std::setprecision(1) << wall << " s\n";
  if (!rep.passed) {
    err << "icedem validate: failed checks:\n";
    for (const validation::Check& c : rep.checks) {
      if (!c.passed) {
        err << "  - " << c.name << ": " << validation::fmt(c.value, 4) << " (target " << c.target
            << ")\n";
      }
    }
    err << "icedem validate: " << rep.targets_line << "\n";
    return 1;
  }
  out << "all " << rep.checks.size() << " checks pass; " << rep.targets_line << "\n";
  return 0;
}

}  // namespace icedem::server
