#include "server/command_args.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace icedem::server {

void CommandArgs::flag(std::string name, bool* set) {
  options_.push_back({std::move(name), "", set, nullptr});
}

void CommandArgs::value(std::string name, std::string needs, std::string* into, bool* given) {
  options_.push_back({std::move(name), std::move(needs), given, into});
}

bool CommandArgs::parse(const std::vector<std::string>& args, std::ostream& err) const {
  for (size_t i = 1; i < args.size(); ++i) {
    const Option* option = nullptr;
    for (const Option& o : options_) {
      if (o.name == args[i]) option = &o;
    }
    if (option != nullptr) {
      if (option->into != nullptr) {
        if (i + 1 >= args.size()) {
          err << "icedem " << command_ << ": " << args[i] << " needs " << option->needs << "\n";
          return false;
        }
        *option->into = args[++i];
      }
      if (option->set != nullptr) *option->set = true;
    } else if (input_ != nullptr && input_->empty() &&
               (args[i] == "-" || args[i].rfind("--", 0) != 0)) {
      *input_ = args[i];
    } else {
      err << "icedem " << command_ << ": unexpected argument '" << args[i]
          << "' (see icedem --help)\n";
      return false;
    }
  }
  return true;
}

bool read_input(const std::string& command, const std::string& what, const std::string& path,
                std::string* text, std::ostream& err) {
  if (path.empty()) {
    err << "icedem " << command << ": give a " << what << " file (or - for standard input)\n";
    return false;
  }
  std::ostringstream s;
  if (path == "-") {
    s << std::cin.rdbuf();
  } else {
    std::ifstream f(path, std::ios::binary);
    if (!f) {
      err << "icedem " << command << ": cannot read " << path << "\n";
      return false;
    }
    s << f.rdbuf();
  }
  *text = s.str();
  return true;
}

std::string default_out_dir(const std::string& path, const std::string& for_stdin) {
  return path == "-" ? for_stdin : std::filesystem::path(path).stem().string() + ".out";
}

bool write_output(const std::string& command, const std::filesystem::path& path,
                  const std::string& content, std::ostream& err) {
  std::ofstream f(path, std::ios::binary);
  f << content;
  f.close();
  if (!f) {
    err << "icedem " << command << ": cannot write " << path.string() << "\n";
    return false;
  }
  return true;
}

}  // namespace icedem::server
