// orchestrator: the command users type, in place of roslaunch. It spawns the nodes of an
// environment, gives the run its own DDS domain, sequences episodes (RESET, acknowledged,
// START, wait for the episode's metrics), restarts a node that dies or stops answering and
// runs the interrupted episode again, and leaves a run directory behind.
//
//   orchestrator scenarios
//   orchestrator eval [SCENARIO] [--policy oracle|random] [--episodes N] [--seed S] [--out DIR]
//   orchestrator report RUN_DIR
#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include "actor_driver/script_player.hpp"
#include "follow_dds/domain.hpp"
#include "follow_dds/participant.hpp"
#include "follow_dds/process.hpp"
#include "follow_dds/topics.hpp"
#include "follow_msgs/msg/EpisodeControlPubSubTypes.h"
#include "follow_msgs/msg/EpisodeMetricsPubSubTypes.h"
#include "follow_msgs/msg/NodeStatusPubSubTypes.h"
#include "follow_node/shutdown.hpp"
#include "follow_scenario/scenario.hpp"
#include "orchestrator/graph.hpp"
#include "orchestrator/report.hpp"
#include "reward_monitor/episode_csv.hpp"
#include "sim_bridge/robot_model.hpp"

namespace {

namespace fs = std::filesystem;
namespace dds = follow::dds;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
namespace C = follow_msgs::msg::EpisodeControl_Constants;

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "orchestrator: %s\n", what.c_str());
  std::exit(2);
}

// A node executable: beside ours in colcon's isolated install, else on PATH.
std::string find_executable(const std::string& package, const std::string& name) {
  const fs::path sibling = fs::path(follow::proc::executable_dir()) / ".." / ".." / package / "bin" / name;
  if (access(sibling.c_str(), X_OK) == 0) return fs::weakly_canonical(sibling).string();
  if (const char* path = std::getenv("PATH")) {
    std::stringstream s(path);
    std::string dir;
    while (std::getline(s, dir, ':'))
      if (access((fs::path(dir) / name).c_str(), X_OK) == 0) return (fs::path(dir) / name).string();
  }
  die("cannot find the node executable '" + name + "' (build the workspace and source install/setup.bash)");
}

// A DDS domain of our own: ROS_DOMAIN_ID when the user set it, else the first id in
// 100..199 whose lock file no other run holds (held until this process exits).
int claim_domain() {
  if (const char* env = std::getenv("ROS_DOMAIN_ID"); env != nullptr && *env != '\0')
    return dds::parse_domain_id(env, "ROS_DOMAIN_ID");
  for (int id = 100; id < 200; ++id) {
    const std::string lock = "/tmp/follow_domain_" + std::to_string(id) + ".lock";
    const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) == 0) return id;  // fd stays open: the lock is ours
    if (fd >= 0) ::close(fd);
  }
  die("no free DDS domain in 100..199 (more than 100 runs at once?); set ROS_DOMAIN_ID");
}

std::string git_revision() {
  follow::proc::SpawnOptions o;
  o.capture_stdout = true;
  try {
    follow::proc::Child git({"git", "-C", FOLLOW_SOURCE_DIR, "rev-parse", "--short", "HEAD"}, o);
    std::string out = git.read_output(5s);
    git.wait_for(5s);
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
    return out.empty() ? "unknown" : out;
  } catch (const std::exception&) {
    return "unknown";
  }
}

struct Node {
  std::string name;   // as it reports itself in NodeStatus
  std::vector<std::string> argv;
  std::unique_ptr<follow::proc::Child> child;
  bool heard = false;              // a heartbeat from this process (this pid)
  bool reset_done = false;         // it handled a RESET (resets_handled > 0)...
  std::uint32_t episode = 0;       // ...for this episode and attempt
  std::uint32_t attempt = 0;
  std::vector<follow::orchestrator::Endpoint> endpoints;  // as last reported
  Clock::time_point last_heartbeat = Clock::now();
  int restarts = 0;
};

class Run {
 public:
  Run(const follow::scenario::Scenario& scenario, std::string policy, int episodes, std::uint64_t seed, fs::path dir,
      int domain, double heartbeat_timeout)
      : scenario_(scenario),
        policy_(std::move(policy)),
        episodes_(episodes),
        seed_(seed),
        dir_(std::move(dir)),
        domain_(domain),
        heartbeat_timeout_(heartbeat_timeout) {}

  int execute() {
    fs::create_directories(dir_ / "logs");
    write_config();
    log_.open(dir_ / "run_log.jsonl", std::ios::app);
    define_nodes();
    dds::ParticipantOptions o;
    o.name = "orchestrator";
    o.domain_id = domain_;
    o.ros_namespace = "/env0";
    participant_ = std::make_unique<dds::Participant>(o);
    control_.emplace(participant_->make_writer<follow_msgs::msg::EpisodeControlPubSubType>(
        follow::topics::kEpisodeControl, dds::QosPreset::kDefault));
    status_.emplace(participant_->make_reader<follow_msgs::msg::NodeStatusPubSubType>(
        follow::topics::kNodeStatus, dds::QosPreset::kDefault, 256));
    metrics_.emplace(participant_->make_reader<follow_msgs::msg::EpisodeMetricsPubSubType>(
        follow::topics::kEpisodeMetrics, dds::QosPreset::kDefault, 64));
    for (auto& n : nodes_) spawn(n);
    wait_for_nodes();

    const auto t0 = Clock::now();
    long steps = 0;
    std::vector<follow::reward::EpisodeMetrics> done;
    for (int e = 0; e < episodes_ && !follow::node::shutdown_requested(); ++e) {
      for (std::uint32_t attempt = 0;; ++attempt) {
        const auto m = run_episode(static_cast<std::uint32_t>(e), attempt);
        if (m) {
          steps += m->length();
          follow::reward::EpisodeMetrics em;
          em.failed = m->failed();
          em.accumulated_reward = m->accumulated_reward();
          em.length = static_cast<int>(m->length());
          done.push_back(em);
          log_ << "{\"event\":\"episode\",\"episode\":" << e << ",\"attempt\":" << attempt
               << ",\"length\":" << m->length() << ",\"failed\":" << (m->failed() ? "true" : "false")
               << ",\"accumulated_reward\":" << m->accumulated_reward() << "}\n"
               << std::flush;
          break;
        }
        if (follow::node::shutdown_requested()) break;
        ++retried_;
      }
      progress(static_cast<int>(done.size()), done, steps, t0);
    }
    std::fprintf(stderr, "\n");
    stop_all();
    const bool interrupted = follow::node::shutdown_requested();
    write_summary();
    return interrupted ? 130 : 0;
  }

 private:
  void define_nodes() {
    const std::string ns = "/env0";
    const std::vector<std::string> common = {"--namespace", ns, "--domain", std::to_string(domain_)};
    const auto robot = follow::sim::load_robot_model(FOLLOW_DEFAULT_URDF);
    const auto& r = scenario_.reward;
    const auto& t = scenario_.termination;
    auto node = [&](const std::string& name, std::vector<std::string> argv) {
      argv.insert(argv.end(), common.begin(), common.end());
      Node n;
      n.name = name;
      n.argv = argv;
      nodes_.push_back(std::move(n));
    };
    node("sim_bridge", {find_executable("sim_bridge", "sim_bridge"), scenario_.file});
    node("actor_driver", {find_executable("actor_driver", "actor_driver"), scenario_.file});
    std::vector<std::string> judge = {find_executable("reward_monitor", "reward_monitor"),
                                      "--csv", (dir_ / "episodes.csv").string(),
                                      "--A", std::to_string(r.A), "--B", std::to_string(r.B), "--C", std::to_string(r.C),
                                      "--d", std::to_string(r.d), "--alpha", r.alpha,
                                      "--lost-distance", std::to_string(t.lost_distance),
                                      "--lost-steps", std::to_string(t.lost_steps),
                                      "--max-steps", std::to_string(t.max_steps),
                                      // the field of view the URDF gives the camera
                                      "--hfov-deg", std::to_string(robot.camera.horizontal_fov * 180.0 / M_PI)};
    if (!t.collisions) judge.push_back("--no-collision-failure");
    node("reward_monitor", judge);
    node("policy", {find_executable("orchestrator", "baseline_policy"), "--kind", policy_});
  }

  void spawn(Node& n) {
    follow::proc::SpawnOptions o;
    o.env = {"LP_NUM_THREADS=0", "FOLLOW_PARENT_PID=" + std::to_string(getpid())};
    o.log_file = (dir_ / "logs" / (n.name + ".log")).string();
    n.child = std::make_unique<follow::proc::Child>(n.argv, o);
    n.heard = n.reset_done = false;
    n.endpoints.clear();
    n.last_heartbeat = Clock::now();
  }

  void drain_status() {
    follow_msgs::msg::NodeStatus s;
    while (status_->take(s)) {
      for (auto& n : nodes_) {
        if (n.name != s.node() || !n.child || static_cast<pid_t>(s.pid()) != n.child->pid()) continue;
        n.last_heartbeat = Clock::now();
        n.heard = s.connected();
        n.reset_done = s.resets_handled() > 0;
        n.episode = s.episode();
        n.attempt = s.attempt();
        n.endpoints.clear();
        for (const auto& e : s.endpoints())
          n.endpoints.push_back({e.topic(), e.writer(), static_cast<int>(e.matched())});
      }
    }
  }

  // Every node up, its own readers connected, and every reader/writer pair of the graph
  // matched from both sides (a first observation written before that would be lost).
  void wait_for_nodes() {
    const auto deadline = Clock::now() + 60s;
    for (;;) {
      drain_status();
      std::vector<std::string> missing;
      std::vector<follow::orchestrator::NodeEndpoints> graph;
      for (auto& n : nodes_) {
        if (auto st = n.child->poll()) die(n.name + " " + st->describe() + " at start; see " +
                                           (dir_ / "logs" / (n.name + ".log")).string());
        if (!n.heard) missing.push_back(n.name + " (no heartbeat, or its readers not connected)");
        graph.push_back({n.name, n.endpoints});
      }
      if (missing.empty()) missing = follow::orchestrator::unmatched_endpoints(graph);
      if (missing.empty()) break;
      if (Clock::now() > deadline) {
        std::string what;
        for (const auto& m : missing) what += (what.empty() ? "" : "; ") + m;
        die("the graph did not connect within 60 s: " + what);
      }
      if (follow::node::shutdown_requested()) return;
      status_->wait_for_data(50ms);
    }
    control_->wait_for_matched(static_cast<int>(nodes_.size()), 30s);
  }

  // A node that died or went silent: the episode in progress is lost, and the whole
  // environment is started afresh. Restarting only that node is not enough: the others
  // still count the dead process's readers and writers as matched until its DDS lease
  // runs out, so nobody could tell when the new one is really connected.
  bool check_nodes(std::uint32_t episode, std::uint32_t attempt) {
    for (auto& n : nodes_) {
      std::string why;
      if (auto st = n.child->poll()) why = st->describe();
      else if (Clock::now() - n.last_heartbeat > std::chrono::duration<double>(heartbeat_timeout_)) {
        why = "no heartbeat for " + std::to_string(heartbeat_timeout_) + " s";
        n.child->signal(SIGKILL);
        n.child->wait_for(5s);
      }
      if (why.empty()) continue;
      std::fprintf(stderr, "\norchestrator: %s %s during episode %u (attempt %u): restarting the environment, the episode runs again\n",
                   n.name.c_str(), why.c_str(), episode, attempt);
      log_ << "{\"event\":\"retry\",\"episode\":" << episode << ",\"attempt\":" << attempt << ",\"node\":\""
           << n.name << "\",\"reason\":\"" << why << "\"}\n"
           << std::flush;
      if (++n.restarts > 5) die(n.name + " failed more than 5 times; see its log in " + (dir_ / "logs").string());
      for (auto& other : nodes_) other.child->stop(3s);
      for (auto& other : nodes_) spawn(other);
      wait_for_nodes();
      return false;
    }
    return true;
  }

  std::optional<follow_msgs::msg::EpisodeMetrics> run_episode(std::uint32_t episode, std::uint32_t attempt) {
    follow_msgs::msg::EpisodeControl c;
    c.episode(episode);
    c.attempt(attempt);
    c.seed(seed_);
    c.scenario(scenario_.name);
    c.command(C::RESET);
    // Every node must have handled this RESET before START. A node that joined late (a
    // restart) may have missed it: it is said again each second, and a repeat before
    // START changes nothing.
    auto resend = Clock::now();
    for (;;) {
      if (Clock::now() >= resend) {
        control_->write(c);
        resend = Clock::now() + 1s;
      }
      drain_status();
      bool all = true;
      for (auto& n : nodes_) all = all && n.reset_done && n.episode == episode && n.attempt == attempt;
      if (all) break;
      if (!check_nodes(episode, attempt) || follow::node::shutdown_requested()) return std::nullopt;
      status_->wait_for_data(20ms);
    }
    c.command(C::START);
    control_->write(c);
    follow_msgs::msg::EpisodeMetrics m;
    for (;;) {
      while (metrics_->take(m))
        if (m.episode() == episode && m.attempt() == attempt) return m;
      drain_status();
      if (!check_nodes(episode, attempt) || follow::node::shutdown_requested()) return std::nullopt;
      metrics_->wait_for_data(50ms);
    }
  }

  void progress(int done, const std::vector<follow::reward::EpisodeMetrics>& eps, long steps, Clock::time_point t0) {
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    double reward = 0;
    int failed = 0;
    for (const auto& e : eps) {
      reward += e.accumulated_reward;
      failed += e.failed ? 1 : 0;
    }
    const double eta = done > 0 ? s / done * (episodes_ - done) : 0;
    std::fprintf(stderr, "\r%s %s: episode %d/%d, mean reward %.1f, failure rate %.2f, %.0f steps/s, %d retried, %.0f s left   ",
                 scenario_.name.c_str(), policy_.c_str(), done, episodes_, done ? reward / done : 0.0,
                 done ? static_cast<double>(failed) / done : 0.0, s > 0 ? steps / s : 0.0, retried_, eta);
  }

  void stop_all() {
    follow_msgs::msg::EpisodeControl c;
    c.command(C::STOP);
    if (control_) control_->write(c);
    for (auto& n : nodes_)
      if (n.child) n.child->stop(3s);
  }

  void write_config() {
    std::ofstream o(dir_ / "config.json");
    o << "{\"scenario\":\"" << scenario_.name << "\",\"scenario_file\":\"" << scenario_.file << "\",\"world\":\""
      << scenario_.world.file << "\",\"policy\":\"" << policy_ << "\",\"episodes\":" << episodes_
      << ",\"seed\":" << seed_ << ",\"control_period\":" << scenario_.control_period << ",\"domain\":" << domain_
      << ",\"reward\":{\"A\":" << scenario_.reward.A << ",\"B\":" << scenario_.reward.B << ",\"C\":"
      << scenario_.reward.C << ",\"d\":" << scenario_.reward.d << ",\"alpha\":\"" << scenario_.reward.alpha
      << "\"},\"termination\":{\"lost_distance\":" << scenario_.termination.lost_distance
      << ",\"lost_steps\":" << scenario_.termination.lost_steps << ",\"max_steps\":" << scenario_.termination.max_steps
      << "},\"git_revision\":\"" << git_revision() << "\",\"version\":\"0.1.0\"}\n";
  }

 public:
  void write_summary() const { summarise_run(dir_, scenario_.name, policy_, retried_); }

  static void summarise_run(const fs::path& dir, const std::string& scenario, const std::string& policy, int retried) {
    const auto csv = follow::reward::read_episode_csv((dir / "episodes.csv").string());
    for (const auto& p : csv.problems) std::fprintf(stderr, "orchestrator: %s\n", p.c_str());
    // An attempt the orchestrator gave up on can still have reached the CSV (the episode
    // ended as a node died): the latest attempt of each episode is the one that counts.
    std::map<std::uint32_t, follow::reward::EpisodeMetrics> latest;
    for (const auto& e : csv.episodes) {
      auto it = latest.find(e.id.episode);
      if (it == latest.end() || e.id.attempt >= it->second.id.attempt) latest[e.id.episode] = e;
    }
    std::vector<follow::reward::EpisodeMetrics> episodes;
    for (const auto& [index, e] : latest) episodes.push_back(e);
    const auto summary = follow::orchestrator::summarise(scenario, policy, episodes, retried);
    std::ofstream(dir / "summary.json") << follow::orchestrator::to_json(summary) << "\n";
    const std::string report = follow::orchestrator::to_markdown(summary, "Run directory: " + dir.string() + ".");
    std::ofstream(dir / "report.md") << report;
    std::printf("%s", report.c_str());
  }

 private:
  const follow::scenario::Scenario& scenario_;
  std::string policy_;
  int episodes_;
  std::uint64_t seed_;
  fs::path dir_;
  int domain_;
  double heartbeat_timeout_;
  int retried_ = 0;
  std::vector<Node> nodes_;
  std::ofstream log_;
  std::unique_ptr<dds::Participant> participant_;
  std::optional<dds::Writer<follow_msgs::msg::EpisodeControlPubSubType>> control_;
  std::optional<dds::Reader<follow_msgs::msg::NodeStatusPubSubType>> status_;
  std::optional<dds::Reader<follow_msgs::msg::EpisodeMetricsPubSubType>> metrics_;
};

int count_retries(const fs::path& log) {
  std::ifstream in(log);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line.find("\"event\":\"retry\"") != std::string::npos;
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"orchestrator: runs the person-following graph per scenario and reports"};
  app.require_subcommand(1);
  auto* scenarios = app.add_subcommand("scenarios", "list the scenarios");
  auto* eval = app.add_subcommand("eval", "evaluate a policy on a scenario");
  std::string scenario_name = "test_base_square", policy = "oracle", out;
  int episodes = 0;
  std::optional<std::uint64_t> seed;
  double heartbeat_timeout = 10.0;
  eval->add_option("scenario", scenario_name, "scenario name or file")->capture_default_str();
  eval->add_option("--policy", policy, "oracle | random")->capture_default_str()->check(CLI::IsMember({"oracle", "random"}));
  eval->add_option("--episodes", episodes, "episodes (default: the scenario's)")->check(CLI::Range(1, 1000000));
  eval->add_option("--seed", seed, "run seed (default: the scenario's)");
  eval->add_option("--out", out, "run directory (default: runs/SCENARIO-POLICY-seedS)");
  eval->add_option("--heartbeat-timeout", heartbeat_timeout, "s of silence before a node is restarted")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 3600.0));
  auto* report = app.add_subcommand("report", "rebuild summary.json and report.md of a run directory");
  std::string run_dir;
  report->add_option("run_dir", run_dir, "run directory")->required()->check(CLI::ExistingDirectory);
  CLI11_PARSE(app, argc, argv);

  try {
    if (*scenarios) {
      for (const auto& dir : follow::scenario::scenario_search_path())
        for (const auto& f : follow::scenario::list_scenario_files(dir)) {
          const auto s = follow::scenario::load_scenario(f);
          std::printf("%-24s %5d episodes  %s\n", s.name.c_str(), s.episodes, f.c_str());
        }
      return 0;
    }
    if (*report) {
      std::ifstream cfg(fs::path(run_dir) / "config.json");
      std::stringstream text;
      text << cfg.rdbuf();
      auto field = [&](const std::string& key) {
        const std::string s = text.str(), k = "\"" + key + "\":\"";
        const auto at = s.find(k);
        if (at == std::string::npos) die(run_dir + "/config.json: no \"" + key + "\" (not a run directory?)");
        return s.substr(at + k.size(), s.find('"', at + k.size()) - at - k.size());
      };
      Run::summarise_run(run_dir, field("scenario"), field("policy"), count_retries(fs::path(run_dir) / "run_log.jsonl"));
      return 0;
    }
    // Everything is checked before anything is spawned.
    const auto scenario = follow::scenario::load_scenario(follow::scenario::resolve_scenario(scenario_name));
    const int n = episodes > 0 ? episodes : scenario.episodes;
    const std::uint64_t s = seed.value_or(scenario.seed);
    const fs::path dir = out.empty() ? fs::path("runs") / (scenario.name + "-" + policy + "-seed" + std::to_string(s))
                                     : fs::path(out);
    if (fs::exists(dir / "episodes.csv"))
      die((dir / "episodes.csv").string() + " exists: choose a new --out (a run directory holds one run)");
    const int domain = claim_domain();
    follow::node::install_shutdown_handlers();
    std::fprintf(stderr, "orchestrator: %s, policy %s, %d episodes, seed %llu, DDS domain %d, run directory %s\n",
                 scenario.name.c_str(), policy.c_str(), n, static_cast<unsigned long long>(s), domain, dir.c_str());
    Run run(scenario, policy, n, s, dir, domain, heartbeat_timeout);
    return run.execute();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orchestrator: %s\n", e.what());
    return 2;
  }
}
