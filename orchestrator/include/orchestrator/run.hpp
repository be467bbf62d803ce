#pragma once
// One run: the node processes of its environments, their DDS wiring, and the loop that
// hands the supervisor what it hears and carries out what it decides. Everything that
// decides lives in Supervisor and Sequencer; this file holds the I/O. Failures throw
// std::runtime_error with one line (the caller prints it).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "follow_scenario/scenario.hpp"
#include "orchestrator/launch.hpp"
#include "orchestrator/report.hpp"

namespace follow::orchestrator {

struct RunSettings {
  std::string policy;  ///< its label in reports ("oracle", "a2c:follow_a2c.pt", ...)
  PolicyPlan plan;
  int episodes = 1;
  int envs = 1;
  std::uint64_t seed = 0;
  std::filesystem::path dir;
  int domain = 0;
  double heartbeat_timeout = 10.0;
  double stall_timeout = 60.0;  ///< s a running episode may go without a step before it runs again
  bool train = false;           ///< the learner is the policy; episodes are handed out until the budget is spent
  long step_budget = 0;         ///< 0: episodes alone
  std::uint32_t first_episode = 0;  ///< a resumed training goes on counting
  double realtime = 0.0;            ///< > 0: sim_bridge steps on its own at this real-time factor
  ScenarioDraw draw;                ///< non-empty: each episode plays a scenario drawn from this pool
  /// Non-empty: bag_recorder records every environment's topics into this bag directory,
  /// and episodes start only once it is matched with every writer.
  std::filesystem::path record;
};

class Run {
 public:
  /// A run of one scenario, or a training run of several (a mix): environment k runs
  /// scenarios[k % n]; they share the first one's reward, termination and control period.
  Run(std::vector<const scenario::Scenario*> scenarios, RunSettings settings);
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  /// Runs it to the end (or a shutdown signal: 130) and writes the run directory.
  int execute();
  /// What execute() reported: the run's Table 5/6 figures.
  const RunSummary& summary() const { return summary_; }

 private:
  struct Impl;
  std::vector<const scenario::Scenario*> scenarios_;
  RunSettings settings_;
  RunSummary summary_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace follow::orchestrator
