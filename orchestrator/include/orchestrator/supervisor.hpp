#pragma once
// The run's supervision, as a pure class: which node to restart and why (it died, went
// silent, did not handle a RESET, or its environment stalled again and again), which
// episodes that abandons (each runs again as its next attempt), and when to give up. It
// holds every environment's Sequencer and what each environment hears of each node. The
// caller does the I/O: it hands in heartbeats, exits and the time, and carries out what
// check() decides (kill, restart, mend the graph), saying so with spawned() and mended().
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "orchestrator/sequencer.hpp"

namespace follow::orchestrator {

struct SupervisorOptions {
  std::chrono::duration<double> heartbeat_timeout = std::chrono::seconds(10);
  /// A running episode may go this long without a step before it runs again; a node has
  /// twice this to handle a RESET.
  std::chrono::duration<double> stall_timeout = std::chrono::seconds(60);
  int stalls_before_restart = 3;  ///< attempts of one episode that stall before its nodes restart
  int max_restarts = 5;           ///< a node restarted more often fails the run
  /// A node not handling a RESET is restarted only while it sends heartbeats (a silent
  /// one is left to the heartbeat timeout): heard within this.
  std::chrono::duration<double> alive_window = std::chrono::seconds(2);
};

/// One episode abandoned by a decision: it runs again as its next attempt.
struct Retry {
  int env = 0;
  episode::EpisodeKey key;  ///< the attempt abandoned
  std::string node;         ///< the failed node(s), empty for a stall
  std::string reason;
};

/// What to do now. Empty (no restart, no retry, no failure) most of the time.
struct Decision {
  std::vector<int> restart;    ///< nodes to restart, once the graph has forgotten them
  bool kill = false;           ///< they are alive: kill them first
  std::string why;
  std::vector<Retry> retries;  ///< episodes abandoned, already set to their next attempt
  std::string fail;            ///< non-empty: a node failed too often; give the run up
  bool empty() const { return restart.empty() && retries.empty() && fail.empty(); }
};

class Supervisor {
 public:
  /// `nodes`: every node's name; `env_nodes[k]`: the nodes environment k hears (its own,
  /// and the policy, which serves every environment).
  Supervisor(std::vector<std::string> nodes, const std::vector<std::vector<int>>& env_nodes,
             SupervisorOptions options, Time now);

  /// A heartbeat of node `node`'s current process on environment `env`'s status topic.
  void heard(int env, int node, bool connected, bool reset_done, episode::EpisodeKey key, std::uint32_t step,
             Time now);
  /// Supervision at `now`. `exited[n]` says how node n's process ended, empty while it
  /// runs. Retries are applied to the sequencers before this returns.
  Decision check(Time now, const std::vector<std::string>& exited);
  /// The decision's nodes run again as new processes: what was heard of the old ones is
  /// forgotten.
  void spawned(const std::vector<int>& nodes, Time now);
  /// The graph is mended: nothing could step or reset meanwhile, so no environment counts
  /// the pause as a stall.
  void mended(Time now);

  int envs() const { return static_cast<int>(envs_.size()); }
  Sequencer& sequencer(int env) { return envs_[static_cast<std::size_t>(env)].sequencer; }
  const std::vector<NodeView>& views(int env) const { return envs_[static_cast<std::size_t>(env)].views; }
  /// Environment k: START or RESET to write now, if any.
  EnvCommand advance(int env, Time now);
  int restarts(int node) const { return restarts_[static_cast<std::size_t>(node)]; }
  const std::string& name(int node) const { return names_[static_cast<std::size_t>(node)]; }
  /// Every view heard (each node up, its readers connected).
  bool all_heard() const;
  /// "sim_bridge and policy": the nodes' names, as decisions and the run log name them.
  std::string names_of(const std::vector<int>& nodes) const;

 private:
  struct Env {
    Sequencer sequencer;
    std::vector<NodeView> views;
  };
  Decision restart(std::vector<int> nodes, bool kill, const std::string& why, Time now);

  std::vector<std::string> names_;
  SupervisorOptions options_;
  std::vector<Env> envs_;
  std::vector<int> restarts_;
};

}  // namespace follow::orchestrator
