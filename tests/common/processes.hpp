#pragma once
// Finding the processes a run started, from /proc.
#include <sys/types.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace follow::testing {

/// Children of `parent` whose command name is `comm`.
inline std::vector<pid_t> children_named(pid_t parent, const std::string& comm) {
  namespace fs = std::filesystem;
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string pid, cmd, state;
    pid_t ppid = 0;
    if (!(stat >> pid >> cmd >> state >> ppid)) continue;
    if (ppid == parent && cmd == "(" + comm + ")") out.push_back(std::stoi(pid));
  }
  return out;
}

}  // namespace follow::testing
