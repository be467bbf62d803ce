#pragma once
// Small file helpers the process tests share.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace follow::testing {

/// The whole of a text file ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace follow::testing
