#pragma once
// The insides of orchestrator::Run, shared by run.cpp (starting the graph, sequencing its
// episodes, stopping it) and run_restart.cpp (the supervisor's decisions carried out:
// nodes killed, started again and the graph mended). Not installed.
#include <sys/types.h>

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "follow_dds/participant.hpp"
#include "follow_dds/process.hpp"
#include "follow_dds/waiter.hpp"
#include "follow_msgs/msg/EpisodeControlPubSubTypes.h"
#include "follow_msgs/msg/EpisodeMetricsPubSubTypes.h"
#include "follow_msgs/msg/NodeStatusPubSubTypes.h"
#include "orchestrator/cpu_time.hpp"
#include "orchestrator/graph.hpp"
#include "orchestrator/run.hpp"
#include "orchestrator/run_dir.hpp"
#include "orchestrator/supervisor.hpp"
#include "reward_monitor/metrics.hpp"

namespace follow::orchestrator {

struct Run::Impl {
  struct Proc {
    NodeSpec spec;
    std::unique_ptr<proc::Child> child;
  };
  struct Env {
    std::string ns;
    int index = 0;
    const scenario::Scenario* scenario = nullptr;
    std::vector<int> nodes;                      // its views, in order
    std::vector<std::vector<Endpoint>> endpoints;  // as each view last reported
    std::optional<dds::Writer<follow_msgs::msg::EpisodeControlPubSubType>> control;
    std::optional<dds::Reader<follow_msgs::msg::NodeStatusPubSubType>> status;
    std::optional<dds::Reader<follow_msgs::msg::EpisodeMetricsPubSubType>> metrics;
    bool recorder_heard = false;
    std::vector<Endpoint> recorder_endpoints;  // as bag_recorder last reported them here
  };

  Impl(const std::vector<const scenario::Scenario*>& scenarios, const RunSettings& s);

  // Starts p's process, its output to its log.
  void spawn(Proc& p);
  // Heartbeats of each node's current process (by its pid) to the supervisor.
  void drain_status(Env& env, int k);
  void drain_all();  // drain_status for every environment
  // Under DDS-Security each node starts once the one before it is heard: started all at
  // once, Fast DDS 2.9 gave up the authentication of some pairs under the start-up load.
  // A node not heard within 10 s then is started again (up to twice): a handshake 2.9
  // gave up is never tried again, but a new participant's are.
  void spawn_settled(Proc& p, bool settle);
  // A node killed by SIGKILL (a restart, or one past its grace at the end) leaves its
  // shared-memory segment, 8 MiB of RAM in /dev/shm, until someone removes it.
  static void remove_stale_shm(const char* whose);
  // Every node process of the run: the graph's, and the recorder when there is one.
  std::vector<const Proc*> all_procs() const;
  // The node processes running now, by their kind of node.
  std::vector<NamedPid> running() const;
  // Every node's endpoints as it last reported them, for unmatched_endpoints.
  std::vector<NodeEndpoints> graph() const;
  // Every node up, its own readers connected, and every reader/writer pair of the graph
  // matched from both sides (a first observation written before that would be lost).
  void wait_for_nodes();
  // Carries out a decision: the abandoned episodes on record, the nodes killed if alive,
  // restarted once every survivor has dropped the dead processes' endpoints (their DDS
  // lease; until then the survivors would count them as matched and the graph would look
  // connected before it is), and the graph mended.
  void carry_out(const Decision& d);
  // Waits until no survivor counts an endpoint of the dead nodes as matched (or 3 leases
  // passed).
  void forget_dead(const std::vector<int>& dead, const std::string& names);
  // A recorder that died takes the run down with it: a bag that silently stopped would
  // pass for a whole one. What was recorded until then stays in its finished chunks.
  void check_recorder(const char* when);
  // How each node's process ended, "" for one still running (the supervisor's input).
  std::vector<std::string> exits();
  // The sequencer's command to an environment's nodes, on its episode-control topic.
  void write(Env& env, const EnvCommand& c);
  // An environment's finished episode, when its reward monitor has reported it.
  void collect_metrics(Env& env, int k);
  void progress();  // the progress line on stderr
  // STOP to every node, each given its grace (the learner 60 s, to write its checkpoint),
  // the recorder last, then the shared memory the killed ones left.
  void stop_all();

  RunSettings settings;
  std::string name;
  RunLog log;
  int retried = 0;
  long steps = 0;
  Clock::time_point t0;
  std::vector<reward::EpisodeMetrics> done;
  std::vector<Proc> procs;
  std::optional<Proc> recorder;  // bag_recorder, with --record: not supervised, never restarted
  std::set<pid_t> heard_pids;    // processes that have sent a heartbeat
  std::optional<Supervisor> supervisor;
  // Destroyed in reverse: the waiter lets go of the readers' conditions, then the readers
  // and writers go, then their participant.
  std::unique_ptr<dds::Participant> participant;
  std::vector<Env> envs;
  dds::Waiter waiter;
};

}  // namespace follow::orchestrator
