// The icedem executable: see server/cli.h.
#include <iostream>
#include <string>
#include <vector>

#include "server/cli.h"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return icedem::server::run_cli(args, std::cout, std::cerr);
}
