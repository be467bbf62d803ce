#pragma once
// orchestrator deploy-check: a policy file in follow_deploy, live against sim_bridge in
// real time on TIAGo's topic names with a 640x480 bgr8 camera, beside the lockstep
// evaluation of the same file on the same episodes.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "follow_scenario/scenario.hpp"

namespace follow::orchestrator {

struct DeployCheckSettings {
  std::string policy_file;  ///< absolute
  int episodes = 10;
  std::uint64_t seed = 0;
  std::filesystem::path out;  ///< deploy/ and lockstep/ run directories, deploy_check.md
  std::vector<std::string> deploy_flags;  ///< more follow_deploy flags
  int width = 640, height = 480;          ///< the simulated camera's image (TIAGo's head camera: 640x480)
  double heartbeat_timeout = 10.0;
  double stall_timeout = 60.0;
};

/// Runs both, prints the comparison and writes OUT/deploy_check.md and .json; the exit
/// status of the runs (0 when both finished).
int run_deploy_check(const scenario::Scenario& scenario, const DeployCheckSettings& settings);

}  // namespace follow::orchestrator
