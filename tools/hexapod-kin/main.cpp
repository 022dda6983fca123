// hexapod-kin: batch kinematics over JSON lines (issue 2 section 3, docs/kinematics.md).
// Usage: hexapod-kin fk|ik|forces|resolution < requests.jsonl > answers.jsonl
#include "commands.hpp"

#include <cstdio>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2 || !hexapod::kin::isCommand(argv[1])) {
    std::fprintf(stderr,
                 "usage: hexapod-kin fk|ik|forces|resolution < requests.jsonl\n"
                 "  one JSON request per line in, one JSON answer per line out (SI units);\n"
                 "  see docs/kinematics.md for the request and answer fields.\n");
    return 2;
  }
  std::ios::sync_with_stdio(false);
  const std::string command = argv[1];
  std::string line;
  while (std::getline(std::cin, line)) {
    const std::string answer = hexapod::kin::handleRequest(command, line);
    std::fwrite(answer.data(), 1, answer.size(), stdout);
    std::fputc('\n', stdout);
    std::fflush(stdout);
  }
  return 0;
}
