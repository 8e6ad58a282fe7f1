// `icedem study STUDY.json --out DIR`: a study (api/study_json.h) run locally on every
// core, through the same validation, cost limits and results table as POST
// /v1/studies: DIR/study.json (the resolved study), results.json, results.csv, one SVG
// plot per varied field and channel, and report.md linking them.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace icedem::server {

int study_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace icedem::server
