// The `icedem` command line: parses arguments and dispatches to the subcommands
// (serve, run, presets, --help, --version). Kept apart from main() so that tests can
// drive it with argument vectors and capture its streams.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace icedem::server {

// Runs the command line `args` (without the program name). Returns the exit code.
int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// The --help text.
std::string usage_text();

}  // namespace icedem::server
