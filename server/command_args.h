// The argument parsing and input reading that `icedem run`, `icedem study` and
// `icedem validate` share, so that they accept and refuse arguments alike and say so
// in the same words ("icedem run: --out needs a directory").
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace icedem::server {

class CommandArgs {
 public:
  explicit CommandArgs(std::string command) : command_(std::move(command)) {}
  // `--name` alone sets *set.
  void flag(std::string name, bool* set);
  // `--name VALUE` stores VALUE in *into (and sets *given, when given); `needs` says
  // what the value is when it is missing ("a directory").
  void value(std::string name, std::string needs, std::string* into, bool* given = nullptr);
  // One argument that is no option (or "-", standard input): the input file.
  void input(std::string* path) { input_ = path; }
  // Parses args[1...]; on an argument it does not take says so on err and returns false.
  bool parse(const std::vector<std::string>& args, std::ostream& err) const;

 private:
  struct Option {
    std::string name;
    std::string needs;  // "" for a flag
    bool* set = nullptr;
    std::string* into = nullptr;
  };
  std::string command_;
  std::vector<Option> options_;
  std::string* input_ = nullptr;
};

// The text of the input argument ("-": standard input), a `what` file ("scenario").
// Without one, or when it cannot be read, says so on err ("icedem <command>: give a
// scenario file (or - for standard input)", "... cannot read <path>") and returns false.
bool read_input(const std::string& command, const std::string& what, const std::string& path,
                std::string* text, std::ostream& err);

// The input read as read_input does and parsed by `parse` (api::parse_scenario_body,
// api::parse_study_body) into *parsed. False after saying why on err: read_input's
// words, or the problem `problem(*parsed)` gives, as JSON.
template <typename Parsed, typename Problem>
bool read_parsed(const std::string& command, const std::string& what, const std::string& path,
                 Parsed (*parse)(std::string_view), Problem (*problem)(const Parsed&),
                 Parsed* parsed, std::ostream& err) {
  std::string text;
  if (!read_input(command, what, path, &text, err)) return false;
  *parsed = parse(text);
  if (parsed->ok()) return true;
  err << problem(*parsed).to_string() << "\n";
  return false;
}

// Where results go when --out is not given: "<stem>.out" beside the working directory,
// or `for_stdin` when the input is standard input.
std::string default_out_dir(const std::string& path, const std::string& for_stdin);

// Writes `content` to `path`; on a failure says "icedem <command>: cannot write
// <path>" on err and returns false.
bool write_output(const std::string& command, const std::filesystem::path& path,
                  const std::string& content, std::ostream& err);

}  // namespace icedem::server
