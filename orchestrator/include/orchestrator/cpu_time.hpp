#pragma once
// The CPU time node processes use, read from /proc, for throughput.json's CPU a step.
#include <sys/types.h>

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace follow::orchestrator {

/// A running node process: its kind of node (the spec's name) and its pid.
using NamedPid = std::pair<std::string, pid_t>;

/// CPU seconds (user and system) process `pid` has used so far; nothing when it has gone.
std::optional<double> cpu_seconds_of(pid_t pid);
/// CPU seconds this process has used so far.
double own_cpu_seconds();
/// CPU seconds each of `procs` has used so far, by pid.
std::map<pid_t, double> cpu_by_pid(const std::vector<NamedPid>& procs);
/// What each kind of node among `procs` used since `before` was taken (a process started
/// since then counts whole), with this process's own since `own_before` as "orchestrator".
std::map<std::string, double> cpu_since(const std::vector<NamedPid>& procs, const std::map<pid_t, double>& before,
                                        double own_before);

}  // namespace follow::orchestrator
