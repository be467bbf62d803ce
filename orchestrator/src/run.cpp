#include "orchestrator/run.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "follow_dds/security.hpp"
#include "follow_dds/topics.hpp"
#include "follow_node/shutdown.hpp"
#include "orchestrator/summaries.hpp"
#include "run_impl.hpp"

namespace follow::orchestrator {
namespace fs = std::filesystem;
using namespace std::chrono_literals;
namespace C = follow_msgs::msg::EpisodeControl_Constants;

Run::Impl::Impl(const std::vector<const scenario::Scenario*>& scenarios, const RunSettings& s)
    : settings(s), log(s.dir / "run_log.jsonl") {
  dds::ParticipantOptions o;
  o.name = "orchestrator";
  o.domain_id = s.domain;
  participant = std::make_unique<dds::Participant>(o);
  std::vector<std::string> names;
  const bool record = !s.record.empty();
  for (auto& spec : plan_nodes(scenarios, s.envs, s.dir, s.domain, s.realtime, s.plan, s.draw.pool_files, record)) {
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

void Run::Impl::spawn(Proc& p) {
  proc::SpawnOptions o;
  o.env = {"LP_NUM_THREADS=0", "FOLLOW_PARENT_PID=" + std::to_string(getpid())};
  // LibTorch's OpenMP threads otherwise spin for a while after each parallel region,
  // taking a core from the simulation of the environments the learner is waiting for.
  if (!std::getenv("OMP_WAIT_POLICY")) o.env.push_back("OMP_WAIT_POLICY=PASSIVE");
  o.log_file = p.spec.log;
  p.child = std::make_unique<proc::Child>(p.spec.argv, o);
}

void Run::Impl::drain_status(Env& env, int k) {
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

void Run::Impl::drain_all() {
  for (std::size_t k = 0; k < envs.size(); ++k) drain_status(envs[k], static_cast<int>(k));
}

auto Run::Impl::all_procs() const -> std::vector<const Proc*> {
  std::vector<const Proc*> all;
  for (const auto& p : procs) all.push_back(&p);
  if (recorder) all.push_back(&*recorder);
  return all;
}

std::vector<NamedPid> Run::Impl::running() const {
  std::vector<NamedPid> r;
  for (const Proc* p : all_procs())
    if (p->child) r.emplace_back(p->spec.name, p->child->pid());
  return r;
}

std::vector<NodeEndpoints> Run::Impl::graph() const {
  std::vector<NodeEndpoints> g;
  for (const auto& env : envs)
    for (std::size_t i = 0; i < env.nodes.size(); ++i)
      g.push_back({procs[static_cast<std::size_t>(env.nodes[i])].spec.name, env.endpoints[i]});
  for (const auto& env : envs)
    if (recorder) g.push_back({recorder->spec.name, env.recorder_endpoints});
  return g;
}

void Run::Impl::wait_for_nodes() {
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

void Run::Impl::check_recorder(const char* when) {
  if (!recorder || !recorder->child) return;
  if (auto st = recorder->child->poll())
    throw std::runtime_error("bag_recorder " + st->describe() + " " + when + ": " + last_line(recorder->spec.log) +
                             " (see " + recorder->spec.log + ")");
}

std::vector<std::string> Run::Impl::exits() {
  std::vector<std::string> exited;
  for (auto& p : procs) {
    auto st = p.child->poll();
    exited.push_back(st ? st->describe() : "");
  }
  return exited;
}

void Run::Impl::write(Env& env, const EnvCommand& c) {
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

void Run::Impl::collect_metrics(Env& env, int k) {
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

void Run::Impl::progress() {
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

void Run::Impl::stop_all() {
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

  // A run that was killed (SIGKILL, a crash) cleaned nothing up: what its participants left
  // in /dev/shm goes now, before this run adds its own (live ones are never touched).
  Impl::remove_stale_shm("earlier runs that were killed");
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
