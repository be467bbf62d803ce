#include "orchestrator/cpu_time.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

namespace follow::orchestrator {

std::optional<double> cpu_seconds_of(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  if (!std::getline(in, stat)) return std::nullopt;
  const auto name_end = stat.rfind(')');  // the command name may hold spaces
  if (name_end == std::string::npos) return std::nullopt;
  std::istringstream fields(stat.substr(name_end + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {  // utime and stime are fields 14 and 15
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  if (!fields) return std::nullopt;
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double own_cpu_seconds() {
  struct rusage u {};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e6;
}

std::map<pid_t, double> cpu_by_pid(const std::vector<NamedPid>& procs) {
  std::map<pid_t, double> m;
  for (const auto& [name, pid] : procs)
    if (auto s = cpu_seconds_of(pid)) m[pid] = *s;
  return m;
}

std::map<std::string, double> cpu_since(const std::vector<NamedPid>& procs, const std::map<pid_t, double>& before,
                                        double own_before) {
  std::map<std::string, double> by_node;
  for (const auto& [name, pid] : procs) {
    const auto now = cpu_seconds_of(pid);
    if (!now) continue;
    const auto it = before.find(pid);
    by_node[name] += *now - (it == before.end() ? 0.0 : it->second);
  }
  by_node["orchestrator"] = own_cpu_seconds() - own_before;
  return by_node;
}

}  // namespace follow::orchestrator
