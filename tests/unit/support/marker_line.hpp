#pragma once
// Broken-config fixtures mark their broken line with a comment ("<- broken"); the tests check
// that an error names that line. Shared by the config and the services' config tests.
#include <catch2/catch.hpp>

#include <fstream>
#include <string>

namespace hexapod::test {

/// 1-based number of the first line of `path` containing `marker`; fails the test if none does.
inline int lineOf(const std::string& path, const std::string& marker) {
  std::ifstream in(path);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find(marker) != std::string::npos) return n;
  }
  FAIL("marker '" << marker << "' not in " << path);
  return 0;
}

}  // namespace hexapod::test
