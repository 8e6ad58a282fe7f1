// `icedem validate [--quick] [--out DIR] [--list-references]`: runs the reference cases
// of docs/model.md §6
// (impact calibration at 1, 10 and 100 MPa, towed iceberg, moored floater: free decay,
// static offset, concentration sweep, the 20% and 90% peaks over seeds) on a pool of
// worker threads and writes DIR/report.md (tables, checks, SVG plots next to it) and
// DIR/report.json (every number of the report).
// Checks (model correctness) decide the exit code: 0 when every check passes, 1 when one
// fails (the failures are listed), 2 on bad arguments. Paper targets (levels against the
// published numbers) are reported met or missed with the remaining factor and do not
// change the exit code. The report does not depend on the number of threads.
// --list-references prints the reference numbers, bands and tolerances
// (validation/references.h) as JSON and runs nothing. The cases, the analysis and the
// report are the validation library's (validation/); this is its command line.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace icedem::server {

int validate_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace icedem::server
