// `icedem run SCENARIO.json [--out DIR]` and `icedem presets [NAME]`: local jobs
// without a server, through exactly the validation and serialisation the HTTP API uses.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace icedem::server {

int run_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
int presets_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace icedem::server
