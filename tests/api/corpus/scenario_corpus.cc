// Prints, for each request of a JSON-lines file, what the API answers: the resolved
// document of a valid request, or the problem body (status, detail, every error with
// its path) of a refused one. Run by tests/api/corpus/check_corpus.sh against two
// builds to show that a refactoring of api/ changed no answer.
#include <fstream>
#include <iostream>
#include <string>

#include "api/scenario_json.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: scenario_corpus REQUESTS.jsonl\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const icedem::api::ParsedScenario parsed = icedem::api::parse_scenario_body(line);
    std::cout << "=== " << ++n << " " << line.substr(0, 120) << "\n";
    if (parsed.ok()) {
      std::cout << parsed.resolved.dump(2) << "\n";
    } else {
      std::cout << icedem::api::scenario_problem(parsed).to_string() << "\n";
    }
  }
  return 0;
}
