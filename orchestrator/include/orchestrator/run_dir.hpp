#pragma once
// The run directory's files, one reader and one writer each (nlohmann-json): config.json
// (what was run), throughput.json, run_log.jsonl (retries, restarts, episodes), the
// agent's counters beside its checkpoint, and a staged recipe's stages.json. A file that is missing, not JSON, or lacks a
// key fails with one line naming the file (and the line of a JSON-lines file).
#include <cstdint>
#include <filesystem>
#include <map>
#include <fstream>
#include <string>
#include <vector>

#include "follow_episode/params.hpp"

namespace follow::orchestrator {

/// config.json: what a run ran. A mix: `scenario` is its name ("a+b"), `scenario_file`
/// and `world` the first scenario's (the clip's episode ran in it), `mix` every file in
/// the order environments were dealt.
struct RunConfig {
  std::string scenario, scenario_file, world, policy;
  int episodes = 0;
  int envs = 1;
  std::uint64_t seed = 0;
  double control_period = 0.5;
  double realtime = 0.0;
  int domain = 0;
  episode::RewardParams reward;
  episode::TerminationParams termination;
  std::vector<std::string> mix;
  std::string pool;  ///< a scenario pool file: each episode plays the one of its scenarios drawn for it
  std::string agent_config;  ///< the training options file, for a training run
  std::string git_revision = "unknown";
  std::string version = "0.1.0";
};

void write_config(const std::filesystem::path& dir, const RunConfig& c);
RunConfig read_config(const std::filesystem::path& dir);

/// throughput.json: environment steps per second over the episodes of a run, and the CPU
/// time each kind of node (sim_bridge, actor_driver, reward_monitor, policy, and the
/// orchestrator itself) spent over them, summed over environments, in ms a step.
struct Throughput {
  int envs = 0;
  std::size_t episodes = 0;
  long steps = 0;
  double seconds = 0.0;
  std::map<std::string, double> cpu_seconds;  ///< by node name, over the stepping only
  int cores = 0;                               ///< of the machine, to read the CPU time against
};
void write_throughput(const std::filesystem::path& dir, const Throughput& t);
double read_steps_per_second(const std::filesystem::path& dir);
/// The CPU ms a step of each node kind, and "all"; empty for a run from before they were kept.
std::map<std::string, double> read_cpu_ms_per_step(const std::filesystem::path& dir);

/// run_log.jsonl: one JSON object a line, flushed as it is written.
class RunLog {
 public:
  explicit RunLog(const std::filesystem::path& file);
  void retry(const std::string& env, std::uint32_t episode, std::uint32_t attempt, const std::string& node,
             const std::string& reason);
  void restart(const std::string& node, const std::string& reason);
  void episode(const std::string& env, std::uint32_t episode, std::uint32_t attempt, std::uint32_t length, bool failed,
               double accumulated_reward);

 private:
  void write(const std::string& line);
  std::ofstream out_;
};

/// The episodes a run ran again: the retry events in its run_log.jsonl (0 without one).
int count_retries(const std::string& run_log);

/// The episodes a training checkpoint has seen, from the counters the agent writes beside
/// it (CHECKPOINT with .json for .pt).
std::uint32_t checkpoint_episodes(const std::string& checkpoint);
/// The environment steps a training checkpoint has seen, from the same counters.
std::uint64_t checkpoint_steps(const std::string& checkpoint);

/// A stage of a staged recipe that finished, as RECIPE_DIR/stages.json records it.
struct FinishedStage {
  std::string name, out, command;
  std::uint64_t env_steps = 0;
};
/// The stages `file` records for recipe `recipe`; none when there is no file. Throws
/// naming the file when it is not JSON, lacks a key, or records another recipe.
std::vector<FinishedStage> read_stages(const std::filesystem::path& file, const std::string& recipe);
/// Writes `stages` of recipe `recipe` to `file` (a temporary file, then a rename).
void write_stages(const std::filesystem::path& file, const std::string& recipe, const std::vector<FinishedStage>& stages);

/// The whole of a text file; throws naming it when it cannot be read.
std::string read_text(const std::filesystem::path& file);

}  // namespace follow::orchestrator
