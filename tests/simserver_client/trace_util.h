#pragma once
// Reads the shared traces (one message per line) for tests.

#include <fstream>
#include <string>
#include <vector>

namespace nomo::wire::testing {

inline std::vector<std::string> ReadTrace(const std::string& name) {
  std::ifstream in(std::string(NOMO_SHARED_DIR) + "/traces/" + name);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

}  // namespace nomo::wire::testing
