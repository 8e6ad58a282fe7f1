// icedem_scenario_table: the scenario's parameter table of docs/api.md, from the field
// table (api/scenario_docs.h).
//
//   icedem_scenario_table                 prints the table
//   icedem_scenario_table --write FILE    puts it into FILE between its marker lines
//   icedem_scenario_table --check FILE    exits 1, saying how to regenerate, when FILE
//                                         holds anything else there (the test
//                                         docs.api_scenario_table runs this)
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "api/scenario_docs.h"

int main(int argc, char** argv) {
  using icedem::api::scenario_fields_markdown;
  const std::string table = scenario_fields_markdown();
  if (argc == 1) {
    std::cout << table;
    return 0;
  }
  const std::string mode = argv[1];
  if (argc != 3 || (mode != "--write" && mode != "--check")) {
    std::cerr << "usage: icedem_scenario_table [--write FILE | --check FILE]\n";
    return 2;
  }
  const std::string path = argv[2];
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::cerr << "icedem_scenario_table: cannot read " << path << "\n";
    return 2;
  }
  std::ostringstream text;
  text << in.rdbuf();
  const auto updated = icedem::api::with_scenario_table(text.str(), table);
  if (!updated) {
    std::cerr << "icedem_scenario_table: " << path << " lacks the marker lines\n  "
              << icedem::api::kScenarioTableBegin << "\n  " << icedem::api::kScenarioTableEnd
              << "\n";
    return 2;
  }
  if (mode == "--check") {
    if (*updated == text.str()) {
      std::cout << path << ": the scenario table is the field table's\n";
      return 0;
    }
    std::cout << path << ": the scenario table differs from what api/scenario_fields.cc gives.\n"
              << "Regenerate it (from the source tree):\n"
              << "  cmake --build build/debug --target icedem_scenario_table && "
                 "build/debug/api/icedem_scenario_table --write docs/api.md\n"
              << "The table the field table gives:\n"
              << table;
    return 1;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << *updated;
  if (!out) {
    std::cerr << "icedem_scenario_table: cannot write " << path << "\n";
    return 2;
  }
  return 0;
}
