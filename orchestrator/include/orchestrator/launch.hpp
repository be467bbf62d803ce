#pragma once
// What a run launches, before anything runs: the executables, the DDS domain, and the
// plan of node processes (their names, logs and command lines) for a scenario or a mix.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "follow_scenario/scenario.hpp"

namespace follow::a2c {
struct TrainingOptions;
}  // namespace follow::a2c

namespace follow::orchestrator {

/// A node executable: beside ours in colcon's isolated install, else on PATH. Throws
/// naming it when neither has it.
std::string find_executable(const std::string& package, const std::string& name);

/// The policy `eval` runs when none is named: the one a2c_agent installs.
std::string shipped_policy();
inline constexpr const char* kShippedPolicyName = "follow_a2c.pt";

/// The policies `--policy` names, run by baseline_policy; any other name is a policy file.
inline const std::vector<std::string> kBaselinePolicies = {"oracle", "safe-oracle", "vision", "tracker", "random"};
/// Those names with `separator` between them, for help texts and errors.
std::string baseline_policy_list(const std::string& separator);

/// What a training run with these options does, for reports and its progress line:
/// "imitation" (the teacher's action the only target), "imitation+A2C" (the teacher's term
/// beside Eq. 1's policy gradient) or "A2C" (Eq. 1 alone).
std::string training_method(const a2c::TrainingOptions& o);

/// How a policy file was trained, for reports: the training_method of the run whose
/// agent_config.json lies beside RUN/agent/FILE, after those of the runs it resumed
/// ("imitation then imitation+A2C"); the shipped file's is its recipe's. "policy" when
/// nothing says.
std::string policy_method(const std::string& file);

/// A DDS domain of our own: ROS_DOMAIN_ID when the user set it, else the first id in
/// 100..199 whose lock file no other run holds (held until this process exits).
int claim_domain();

/// `git rev-parse --short HEAD` of the source tree, "unknown" without git.
std::string git_revision();

/// The last non-empty line of a log file (what a node said as it died).
std::string last_line(const std::string& path);

/// `flag value` at the end of a command line, in place of any earlier value of `flag`.
void set_option(std::vector<std::string>& argv, const std::string& flag, const std::string& value);

/// Exits quietly with status 2 when a2c_agent cannot load `file` as a policy (it says
/// why on stderr): a file that is not a policy fails before anything is spawned.
void check_policy_file(const std::string& file);

/// Environment k of a mix of scenarios runs the (k mod n)th.
const scenario::Scenario* scenario_of_env(const std::vector<const scenario::Scenario*>& mix, int k);
/// The world file of each of `envs` environments of a mix, in order.
std::vector<std::string> world_files(const std::vector<const scenario::Scenario*>& mix, int envs);
/// "a+b" for a mix, the scenario's own name alone.
std::string mix_name(const std::vector<const scenario::Scenario*>& mix);
/// Why scenario `b` cannot train in one mix with `a` ("" when it can): the environments
/// of a run share one judge's settings, one learner's control period.
std::string mix_mismatch(const scenario::Scenario& a, const scenario::Scenario& b);

/// What drives the environments.
struct PolicyPlan {
  std::string kind;         ///< oracle | safe-oracle | vision | random (baseline_policy)
  std::string policy_file;  ///< a learned policy (a2c_agent --mode eval)
  bool sample = false;
  double oracle_lead = 0.0;    ///< oracle, safe-oracle: their lead, s (baseline_policy --lead)
  std::string replay_actions;  ///< an episode log to play (baseline_policy --kind replay)
  std::string agent_config;    ///< training: the options file (a2c_agent --mode train)
  /// deploy-check: policy_file runs in follow_deploy on TIAGo's topic names, live against
  /// sim_bridge in real time with a 640x480 bgr8 camera (one environment).
  bool deploy = false;
  std::vector<std::string> deploy_flags;  ///< more follow_deploy flags
  int deploy_width = 640, deploy_height = 480;  ///< the simulated camera's image in deploy-check
};

/// What deploy-check's sim_bridge and follow_deploy use: TIAGo's names on Humble.
inline constexpr const char* kTiagoCamera = "/head_front_camera/rgb/image_raw";
inline constexpr const char* kTiagoCmdVel = "/mobile_base_controller/cmd_vel_unstamped";

/// The scenarios the episodes of a run draw from (a procedural family's train split),
/// shared out between the environments: environment k plays the scenarios of its own
/// shard, so that each node loads only those (a world's SDF takes about 0.1 s to parse).
struct ScenarioDraw {
  std::vector<std::string> pool_files;            ///< one per environment (follow_scenario/pool.hpp)
  std::vector<std::vector<std::string>> names;    ///< the scenarios of each, in its order
  std::string all_file;                           ///< every scenario: the learner's teacher reads it
  std::string label;                              ///< the run's name in reports, e.g. "rooms-v1-train-200"
  bool empty() const { return names.empty(); }
};
/// Shares `files` (with their scenario names) out over `envs` environments: environment k
/// gets files k, k + envs, ...; each shard's pool file is written to `dir`/pool_envK.txt
/// and all of them to `dir`/pool.txt. Fewer files than environments: every environment
/// gets them all.
ScenarioDraw share_out(const std::vector<std::string>& files, const std::vector<std::string>& names, int envs,
                       const std::filesystem::path& dir, const std::string& label);
/// The scenario of `episode` in environment `env` of a run seeded `seed`: one of the
/// environment's shard, uniformly, from (seed, episode, "orchestrator.scenario"), so every
/// attempt of an episode plays the same world.
const std::string& drawn_scenario(const ScenarioDraw& draw, int env, std::uint64_t seed, std::uint32_t episode);

/// One node process of a run.
struct NodeSpec {
  std::string name;  ///< as it reports itself in NodeStatus
  std::string log;   ///< its log file, in the run directory's logs/
  std::vector<std::string> argv;
};

/// "/env0,/env1,..." for `envs` environments: the --namespace of a node serving them all.
std::string namespace_list(int envs);

/// bag_recorder recording every environment of a run into the bag directory `bag`.
NodeSpec plan_recorder(int envs, const std::filesystem::path& dir, const std::filesystem::path& bag, int domain);

/// Every node of a run into `dir`: per environment k (namespace /envK) its sim_bridge,
/// actor_driver and reward_monitor, in that order, then the one policy that serves them
/// all. Environment k's nodes are 3k..3k+2; the policy is last.
/// With pool files (one per environment), each environment's sim_bridge and actor_driver
/// read its own, to play what each RESET names. A recorded lockstep run's sim_bridges keep
/// every frame until each reader has it (--lossless-frames).
std::vector<NodeSpec> plan_nodes(const std::vector<const scenario::Scenario*>& mix, int envs,
                                 const std::filesystem::path& dir, int domain, double realtime,
                                 const PolicyPlan& policy, const std::vector<std::string>& pool_files = {},
                                 bool record = false);

}  // namespace follow::orchestrator
