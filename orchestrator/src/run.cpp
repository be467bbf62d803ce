#include "orchestrator/run.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "follow_dds/participant.hpp"
#include "follow_dds/process.hpp"
#include "follow_dds/security.hpp"
#include "follow_dds/shm.hpp"
#include "follow_dds/topics.hpp"
#include "follow_dds/waiter.hpp"
#include "follow_msgs/msg/EpisodeControlPubSubTypes.h"
#include "follow_msgs/msg/EpisodeMetricsPubSubTypes.h"
#include "follow_msgs/msg/NodeStatusPubSubTypes.h"
#include "follow_node/shutdown.hpp"
#include "orchestrator/cpu_time.hpp"
#include "orchestrator/graph.hpp"
#include "orchestrator/run_dir.hpp"
#include "orchestrator/summaries.hpp"
#include "orchestrator/supervisor.hpp"
#include "reward_monitor/metrics.hpp"

namespace follow::orchestrator {
namespace fs = std::filesystem;
using namespace std::chrono_literals;
namespace C = follow_msgs::msg::EpisodeControl_Constants;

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

  Impl(const std::vector<const scenario::Scenario*>& scenarios, const RunSettings& s)
      : settings(s), log(s.dir / "run_log.jsonl") {
    dds::ParticipantOptions o;
    o.name = "orchestrator";
    o.domain_id = s.domain;
    participant = std::make_unique<dds::Participant>(o);
    std::vector<std::string> names;
    for (auto& spec : plan_nodes(scenarios, s.envs, s.dir, s.domain, s.realtime, s.plan, s.draw.pool_files)) {
      names.push_back(spec.name);
      procs.push_back({std::move(spec), nullptr});
    }
    if (!s.record.empty()) recorder = Proc{plan_recorder(s.envs, s.dir, s.record, s.domain), nullptr};
    const int policy = static_cast<int>(procs.size()) - 1;
    std::vector<std::vector<int>> env_nodes;
    for (int k = 0; k < s.envs; ++k) {
      Env env;
      env.ns = "/env" + std::to_string(k);
      env.index = k;
      env.scenario = s.draw.empty() ? scenario_of_env(scenarios, k) : nullptr;
      env.nodes = {3 * k, 3 * k + 1, 3 * k + 2, policy};
      env.endpoints.resize(env.nodes.size());
      env.control.emplace(participant->make_writer<follow_msgs::msg::EpisodeControlPubSubType>(
          env.ns + "/" + topics::kEpisodeControl, dds::QosPreset::kDefault));
      env.status.emplace(participant->make_reader<follow_msgs::msg::NodeStatusPubSubType>(
          env.ns + "/" + topics::kNodeStatus, dds::QosPreset::kDefault, 256));
      env.metrics.emplace(participant->make_reader<follow_msgs::msg::EpisodeMetricsPubSubType>(
          env.ns + "/" + topics::kEpisodeMetrics, dds::QosPreset::kDefault, 64));
      waiter.add(*env.status);
      waiter.add(*env.metrics);
      env_nodes.push_back(env.nodes);
      envs.push_back(std::move(env));
    }
    SupervisorOptions so;
    so.heartbeat_timeout = std::chrono::duration<double>(s.heartbeat_timeout);
    so.stall_timeout = std::chrono::duration<double>(s.stall_timeout);
    supervisor.emplace(names, env_nodes, so, Clock::now());
  }

  void spawn(Proc& p) {
    proc::SpawnOptions o;
    o.env = {"LP_NUM_THREADS=0", "FOLLOW_PARENT_PID=" + std::to_string(getpid())};
    // LibTorch's OpenMP threads otherwise spin for a while after each parallel region,
    // taking a core from the simulation of the environments the learner is waiting for.
    if (!std::getenv("OMP_WAIT_POLICY")) o.env.push_back("OMP_WAIT_POLICY=PASSIVE");
    o.log_file = p.spec.log;
    p.child = std::make_unique<proc::Child>(p.spec.argv, o);
  }

  // Heartbeats of each node's current process (by its pid) to the supervisor.
  void drain_status(Env& env, int k) {
    follow_msgs::msg::NodeStatus s;
    while (env.status->take(s)) {
      heard_pids.insert(static_cast<pid_t>(s.pid()));
      if (recorder && recorder->child && s.node() == recorder->spec.name &&
          static_cast<pid_t>(s.pid()) == recorder->child->pid()) {
        env.recorder_heard = true;
        env.recorder_endpoints.clear();
        for (const auto& e : s.endpoints())
          env.recorder_endpoints.push_back({e.topic(), e.writer(), static_cast<int>(e.matched())});
        continue;
      }
      for (std::size_t i = 0; i < env.nodes.size(); ++i) {
        const Proc& p = procs[static_cast<std::size_t>(env.nodes[i])];
        if (p.spec.name != s.node() || !p.child || static_cast<pid_t>(s.pid()) != p.child->pid()) continue;
        supervisor->heard(k, env.nodes[i], s.connected(), s.resets_handled() > 0, {s.episode(), s.attempt()}, s.step(),
                          Clock::now());
        env.endpoints[i].clear();
        for (const auto& e : s.endpoints())
          env.endpoints[i].push_back({e.topic(), e.writer(), static_cast<int>(e.matched())});
      }
    }
  }
  void drain_all() {
    for (std::size_t k = 0; k < envs.size(); ++k) drain_status(envs[k], static_cast<int>(k));
  }

  // Under DDS-Security each node starts once the one before it is heard: started all at
  // once, Fast DDS 2.9 gave up the authentication of some pairs under the start-up load.
  // A node not heard within 10 s then is started again (up to twice): a handshake 2.9
  // gave up is never tried again, but a new participant's are.
  void spawn_settled(Proc& p, bool settle) {
    spawn(p);
    if (!settle) return;
    for (int tries = 0;; ++tries) {
      const auto deadline = Clock::now() + 10s;
      while (!heard_pids.count(p.child->pid()) && Clock::now() < deadline && !node::shutdown_requested()) {
        if (p.child->poll()) return;  // wait_for_nodes says why
        drain_all();
        waiter.wait(50ms);
      }
      if (heard_pids.count(p.child->pid()) || tries == 2 || node::shutdown_requested()) return;
      std::fprintf(stderr, "orchestrator: %s not heard 10 s after it started under DDS-Security: starting it again\n",
                   p.spec.name.c_str());
      p.child->signal(SIGKILL);
      p.child->wait_for(5s);
      remove_stale_shm("killed nodes");
      spawn(p);
    }
  }

  // A node killed by SIGKILL (a restart, or one past its grace at the end) leaves its
  // shared-memory segment, 8 MiB of RAM in /dev/shm, until someone removes it.
  static void remove_stale_shm(const char* whose) {
    const auto stale = dds::remove_stale_shm();
    if (stale.segments + stale.ports > 0)
      std::fprintf(stderr, "orchestrator: removed %d shared-memory segment(s) and %d port(s) (%.1f MB) that %s left in /dev/shm\n",
                   stale.segments, stale.ports, static_cast<double>(stale.bytes) / 1e6, whose);
  }

  // Every node process of the run: the graph's, and the recorder when there is one.
  std::vector<const Proc*> all_procs() const {
    std::vector<const Proc*> all;
    for (const auto& p : procs) all.push_back(&p);
    if (recorder) all.push_back(&*recorder);
    return all;
  }
  // The node processes running now, by their kind of node.
  std::vector<NamedPid> running() const {
    std::vector<NamedPid> r;
    for (const Proc* p : all_procs())
      if (p->child) r.emplace_back(p->spec.name, p->child->pid());
    return r;
  }

  std::vector<NodeEndpoints> graph() const {
    std::vector<NodeEndpoints> g;
    for (const auto& env : envs)
      for (std::size_t i = 0; i < env.nodes.size(); ++i)
        g.push_back({procs[static_cast<std::size_t>(env.nodes[i])].spec.name, env.endpoints[i]});
    for (const auto& env : envs)
      if (recorder) g.push_back({recorder->spec.name, env.recorder_endpoints});
    return g;
  }

  // Every node up, its own readers connected, and every reader/writer pair of the graph
  // matched from both sides (a first observation written before that would be lost).
  void wait_for_nodes() {
    const auto deadline = Clock::now() + 60s;
    for (;;) {
      drain_all();
      std::vector<std::string> missing;
      for (std::size_t k = 0; k < envs.size(); ++k) {
        const auto& views = supervisor->views(static_cast<int>(k));
        for (const auto& v : views) {
          const Proc& p = procs[static_cast<std::size_t>(v.node)];
          if (auto st = p.child->poll())
            throw std::runtime_error(p.spec.name + " " + st->describe() + " at start: " + last_line(p.spec.log) +
                                     " (see " + p.spec.log + ")");
          if (!v.heard) missing.push_back(p.spec.name + " in " + envs[k].ns + " (no heartbeat, or its readers not connected)");
        }
        if (recorder && !envs[k].recorder_heard) missing.push_back("bag_recorder in " + envs[k].ns + " (no heartbeat)");
      }
      check_recorder("at start");
      if (missing.empty()) missing = unmatched_endpoints(graph());
      if (missing.empty()) break;
      if (Clock::now() > deadline) {
        std::string what;
        for (const auto& m : missing) what += (what.empty() ? "" : "; ") + m;
        throw std::runtime_error("the graph did not connect within 60 s: " + what);
      }
      if (node::shutdown_requested()) return;
      waiter.wait(50ms);
    }
    for (auto& env : envs) env.control->wait_for_matched(static_cast<int>(env.nodes.size()) + (recorder ? 1 : 0), 30s);
  }

  // Carries out a decision: the abandoned episodes on record, the nodes killed if alive,
  // restarted once every survivor has dropped the dead processes' endpoints (their DDS
  // lease; until then the survivors would count them as matched and the graph would look
  // connected before it is), and the graph mended.
  void carry_out(const Decision& d) {
    const std::string names = supervisor->names_of(d.restart);
    for (const auto& r : d.retries) {
      const std::string& ns = envs[static_cast<std::size_t>(r.env)].ns;
      if (r.node.empty())
        std::fprintf(stderr, "\norchestrator: episode %u (attempt %u) in %s %s: it runs again\n", r.key.episode,
                     r.key.attempt, ns.c_str(), r.reason.c_str());
      else
        std::fprintf(stderr, "\norchestrator: %s %s during episode %u (attempt %u) in %s: restarting, the episode runs again\n",
                     names.c_str(), r.reason.c_str(), r.key.episode, r.key.attempt, ns.c_str());
      log.retry(ns, r.key.episode, r.key.attempt, r.node, r.reason);
      ++retried;
    }
    if (d.restart.empty()) return;
    if (d.retries.empty()) {  // between episodes: nothing to run again, but the restart is on record
      std::fprintf(stderr, "\norchestrator: %s %s between episodes: restarting\n", names.c_str(), d.why.c_str());
      log.restart(names, d.why);
    }
    if (!d.fail.empty()) throw std::runtime_error(d.fail + "; see " + procs[static_cast<std::size_t>(d.restart.front())].spec.log);
    for (int n : d.restart) {
      Proc& p = procs[static_cast<std::size_t>(n)];
      if (d.kill) {
        p.child->signal(SIGKILL);
        p.child->wait_for(5s);
      }
      const fs::path checkpoint = settings.dir / "agent" / "latest.pt";
      if (settings.train && n == static_cast<int>(procs.size()) - 1 && fs::exists(checkpoint))
        set_option(p.spec.argv, "--resume", checkpoint.string());  // at most the episodes since are lost
      // A restarted node talks UDP only. Over shared memory, a node frozen past its lease
      // and then restarted sometimes heard no RESET again, however often it was restarted
      // (about 1 run in 6 of the lease-pause test; none in 10 with this). The likely cause:
      // the new process takes its predecessor's participant id, so its port, and Fast DDS
      // 2.9 peers that kept writing into the hung process's port deliver nothing to the new
      // one (as in eProsima/Fast-DDS#5053).
      set_option(p.spec.argv, "--transport", "udp");
      if (p.spec.name == "sim_bridge") {
        // The clock of a new sim_bridge starts 10^8 s (over 3 years of simulated time) past
        // its predecessor's: a survivor still holding a message of the dead process's,
        // stamped with a time the new one would reach again, would pair it with the new one's.
        set_option(p.spec.argv, "--clock-start", std::to_string(100000000LL * supervisor->restarts(n)));
      }
    }
    if (d.kill) remove_stale_shm("killed nodes");
    forget_dead(d.restart, names);
    for (int n : d.restart) spawn(procs[static_cast<std::size_t>(n)]);
    supervisor->spawned(d.restart, Clock::now());
    for (auto& env : envs)
      for (std::size_t i = 0; i < env.nodes.size(); ++i)
        if (std::find(d.restart.begin(), d.restart.end(), env.nodes[i]) != d.restart.end()) env.endpoints[i].clear();
    wait_for_nodes();
    supervisor->mended(Clock::now());
  }

  // Waits until no survivor counts an endpoint of the dead nodes as matched (or 3 leases
  // passed).
  void forget_dead(const std::vector<int>& dead, const std::string& names) {
    const auto is_dead = [&](int n) { return std::find(dead.begin(), dead.end(), n) != dead.end(); };
    std::map<std::pair<std::string, bool>, int> dead_endpoints;  // (topic, writer) -> count
    std::vector<std::pair<std::pair<std::size_t, std::size_t>, std::vector<Endpoint>>> before;  // (env, view)
    for (std::size_t k = 0; k < envs.size(); ++k)
      for (std::size_t i = 0; i < envs[k].nodes.size(); ++i) {
        if (is_dead(envs[k].nodes[i]))
          for (const auto& e : envs[k].endpoints[i]) ++dead_endpoints[{e.topic, e.writer}];
        else
          before.push_back({{k, i}, envs[k].endpoints[i]});
      }
    const double lease = dds::ParticipantOptions{}.lease_seconds;
    const auto deadline = Clock::now() + 3 * std::chrono::duration<double>(lease);
    for (;;) {
      drain_all();
      bool gone = true;
      for (const auto& [at, endpoints] : before)
        for (const auto& e : endpoints) {
          const auto it = dead_endpoints.find({e.topic, !e.writer});
          if (it == dead_endpoints.end()) continue;
          int now = e.matched;
          for (const auto& n : envs[at.first].endpoints[at.second])
            if (n.topic == e.topic && n.writer == e.writer) now = n.matched;
          gone = gone && now <= e.matched - it->second;
        }
      if (gone || node::shutdown_requested()) return;
      if (Clock::now() > deadline) {
        // The episodes then started may lose their first messages; a stalled one runs again.
        std::fprintf(stderr, "orchestrator: the other nodes still count %s's old endpoints after %.0f s; restarting anyway\n",
                     names.c_str(), 3 * lease);
        return;
      }
      waiter.wait(50ms);
    }
  }

  // A recorder that died takes the run down with it: a bag that silently stopped would
  // pass for a whole one. What was recorded until then stays in its finished chunks.
  void check_recorder(const char* when) {
    if (!recorder || !recorder->child) return;
    if (auto st = recorder->child->poll())
      throw std::runtime_error("bag_recorder " + st->describe() + " " + when + ": " + last_line(recorder->spec.log) +
                               " (see " + recorder->spec.log + ")");
  }

  std::vector<std::string> exits() {
    std::vector<std::string> exited;
    for (auto& p : procs) {
      auto st = p.child->poll();
      exited.push_back(st ? st->describe() : "");
    }
    return exited;
  }

  void write(Env& env, const EnvCommand& c) {
    if (c.kind == EnvCommand::Kind::kNone) return;
    follow_msgs::msg::EpisodeControl m;
    m.episode(c.key.episode);
    m.attempt(c.key.attempt);
    m.seed(settings.seed);
    m.scenario(settings.draw.empty() ? env.scenario->name
                                     : drawn_scenario(settings.draw, env.index, settings.seed, c.key.episode));
    m.command(c.kind == EnvCommand::Kind::kStart ? C::START : C::RESET);
    env.control->write(m);
  }

  void collect_metrics(Env& env, int k) {
    follow_msgs::msg::EpisodeMetrics m;
    while (env.metrics->take(m)) {
      if (!supervisor->sequencer(k).finish({m.episode(), m.attempt()})) continue;  // an abandoned attempt's
      steps += m.length();
      reward::EpisodeMetrics em;
      em.failed = m.failed();
      em.accumulated_reward = m.accumulated_reward();
      em.length = static_cast<int>(m.length());
      done.push_back(em);
      log.episode(env.ns, m.episode(), m.attempt(), m.length(), m.failed(), m.accumulated_reward());
      progress();
      return;
    }
  }

  void progress() {
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    const int n_done = static_cast<int>(done.size());
    double eta = n_done > 0 ? s / n_done * (settings.episodes - n_done) : 0;
    if (settings.step_budget > 0 && steps > 0)
      eta = std::min(eta, s / static_cast<double>(steps) * static_cast<double>(settings.step_budget - steps));
    // Training: the failure rate and reward of the last 100 episodes, the learning curve now.
    const std::size_t window = settings.train ? std::min<std::size_t>(100, done.size()) : done.size();
    double reward = 0;
    int failed = 0;
    for (std::size_t i = done.size() - window; i < done.size(); ++i) {
      reward += done[i].accumulated_reward;
      failed += done[i].failed ? 1 : 0;
    }
    const int n = static_cast<int>(window);
    std::fprintf(stderr, "\r%s %s: episode %d/%d, step %ld%s, mean reward %.1f, failure rate %.2f%s, %.0f steps/s, %d retried, %.0f s left   ",
                 name.c_str(), settings.policy.c_str(), n_done, settings.episodes, steps,
                 settings.step_budget > 0 ? ("/" + std::to_string(settings.step_budget)).c_str() : "",
                 n ? reward / n : 0.0, n ? static_cast<double>(failed) / n : 0.0,
                 settings.train ? " (last 100)" : "", s > 0 ? static_cast<double>(steps) / s : 0.0, retried, eta);
  }

  void stop_all() {
    follow_msgs::msg::EpisodeControl c;
    c.command(C::STOP);
    for (auto& env : envs) env.control->write(c);
    // The learner writes its last checkpoint as it stops: give it time.
    for (auto& p : procs) {
      if (!p.child || p.child->poll()) continue;
      const auto grace = p.spec.name == "policy" ? 60s : 3s;
      if (p.child->stop(grace).signal == SIGKILL)
        std::fprintf(stderr, "orchestrator: %s did not stop within %lld s of SIGTERM: killed (see %s)\n", p.spec.name.c_str(),
                     static_cast<long long>(grace.count()), p.spec.log.c_str());
    }
    // The recorder last, once every writer is gone: it drains what is in flight and
    // finishes the bag.
    if (recorder && recorder->child && !recorder->child->poll()) {
      const auto st = recorder->child->stop(30s);
      if (!st.ok())
        std::fprintf(stderr, "orchestrator: bag_recorder %s as it stopped: %s (see %s)\n", st.describe().c_str(),
                     last_line(recorder->spec.log).c_str(), recorder->spec.log.c_str());
    }
    remove_stale_shm("stopped or killed nodes");
  }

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

Run::Run(std::vector<const scenario::Scenario*> scenarios, RunSettings settings)
    : scenarios_(std::move(scenarios)), settings_(std::move(settings)) {}

Run::~Run() = default;

int Run::execute() {
  fs::create_directories(settings_.dir / "logs");
  const scenario::Scenario& first = *scenarios_.front();
  RunConfig config;
  config.scenario = settings_.draw.empty() ? mix_name(scenarios_) : settings_.draw.label;
  config.scenario_file = first.file;
  config.world = first.world.file;
  config.policy = settings_.policy;
  config.episodes = settings_.episodes;
  config.envs = settings_.envs;
  config.seed = settings_.seed;
  config.control_period = first.control_period;
  config.realtime = settings_.realtime;
  config.domain = settings_.domain;
  config.reward = first.reward;
  config.termination = first.termination;
  for (const auto* s : scenarios_) config.mix.push_back(s->file);
  config.pool = settings_.draw.all_file;
  config.agent_config = settings_.plan.agent_config;
  config.git_revision = git_revision();
  write_config(settings_.dir, config);

  impl_ = std::make_unique<Impl>(scenarios_, settings_);
  Impl& r = *impl_;
  r.name = config.scenario;
  const bool settle = dds::security_enabled();
  if (r.recorder) r.spawn_settled(*r.recorder, settle);  // first: its readers are there when the writers come
  for (auto& p : r.procs) r.spawn_settled(p, settle);
  r.wait_for_nodes();

  r.t0 = Clock::now();
  const auto cpu_before = cpu_by_pid(r.running());
  const double own_cpu_before = own_cpu_seconds();
  int next = 0;
  // Evaluation runs exactly its episodes. Training keeps every environment busy (the
  // learner steps all of them together) until the budget is spent; the episodes then in
  // progress are dropped.
  auto budget_spent = [&] {
    return static_cast<int>(r.done.size()) >= settings_.episodes ||
           (settings_.step_budget > 0 && r.steps >= settings_.step_budget);
  };
  try {
    while (!budget_spent() && !node::shutdown_requested()) {
      r.drain_all();
      r.check_recorder("during the run");
      const Decision d = r.supervisor->check(Clock::now(), r.exits());
      if (!d.empty()) r.carry_out(d);
      for (int k = 0; k < settings_.envs; ++k) {
        auto& env = r.envs[static_cast<std::size_t>(k)];
        Sequencer& s = r.supervisor->sequencer(k);
        if (s.phase() == Phase::kIdle && (settings_.train || next < settings_.episodes))
          s.begin(settings_.first_episode + static_cast<std::uint32_t>(next++), Clock::now());
        r.write(env, r.supervisor->advance(k, Clock::now()));
        if (s.phase() == Phase::kRunning) r.collect_metrics(env, k);
      }
      r.waiter.wait(20ms);
    }
  } catch (...) {
    r.stop_all();  // what the run made so far stays in its directory
    throw;
  }
  std::fprintf(stderr, "\n");
  const double seconds = std::chrono::duration<double>(Clock::now() - r.t0).count();
  Throughput t;
  t.envs = settings_.envs;
  t.episodes = r.done.size();
  t.steps = r.steps;
  t.seconds = seconds;
  t.cpu_seconds = cpu_since(r.running(), cpu_before, own_cpu_before);
  t.cores = static_cast<int>(std::thread::hardware_concurrency());
  write_throughput(settings_.dir, t);
  r.stop_all();
  const bool interrupted = node::shutdown_requested();
  summary_ = summarise_run(settings_.dir, config.scenario, settings_.policy, r.retried);
  return interrupted ? 130 : 0;
}

}  // namespace follow::orchestrator
