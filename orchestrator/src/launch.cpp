#include "orchestrator/launch.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "a2c_agent/config.hpp"
#include "follow_dds/domain.hpp"
#include "follow_episode/random.hpp"
#include "follow_scenario/pool.hpp"
#include "follow_dds/process.hpp"
#include "sim_bridge/robot_model.hpp"
#include "orchestrator/recipes.hpp"

namespace follow::orchestrator {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string find_executable(const std::string& package, const std::string& name) {
  const fs::path sibling = fs::path(proc::executable_dir()) / ".." / ".." / package / "bin" / name;
  if (access(sibling.c_str(), X_OK) == 0) return fs::weakly_canonical(sibling).string();
  if (const char* path = std::getenv("PATH")) {
    std::stringstream s(path);
    std::string dir;
    while (std::getline(s, dir, ':'))
      if (access((fs::path(dir) / name).c_str(), X_OK) == 0) return (fs::path(dir) / name).string();
  }
  throw std::runtime_error("cannot find the node executable '" + name +
                           "' (build the workspace and source install/setup.bash)");
}

std::string shipped_policy() {
  const fs::path p = fs::path(proc::executable_dir()) / ".." / ".." / "a2c_agent" / "share" / "a2c_agent" / "policy" /
                     kShippedPolicyName;
  if (!fs::is_regular_file(p))
    throw std::runtime_error("the shipped policy " + p.string() +
                             " is not installed (build a2c_agent), or name one with --policy");
  return fs::weakly_canonical(p).string();
}

std::string baseline_policy_list(const std::string& separator) {
  std::string list;
  for (const auto& name : kBaselinePolicies) list += (list.empty() ? "" : separator) + name;
  return list;
}

std::string training_method(const a2c::TrainingOptions& o) {
  return o.a2c.teacher_coef <= 0.0f ? "A2C" : o.a2c.pg_coef > 0.0f ? "imitation+A2C" : "imitation";
}

namespace {
std::string policy_method(const std::string& file, int depth) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(file, ec);
  try {
    if (!ec && canonical.string() == shipped_policy()) return default_recipe().label;  // it made the shipped file
  } catch (const std::runtime_error&) {
    // no shipped policy installed: it is not that one
  }
  const fs::path config = canonical.parent_path().parent_path() / "agent_config.json";
  if (ec || !fs::is_regular_file(config)) return "policy";
  try {
    const a2c::TrainingOptions o = a2c::read_training_options(config.string());
    const std::string own = training_method(o);
    // Resumed from another run (RUN/agent/latest.pt): what that one was, then this.
    // A run resumed in its own directory names itself: the depth bounds the chain.
    const std::string before = o.resume.empty() || depth >= 8 ? "policy" : policy_method(o.resume, depth + 1);
    return before == "policy" || before == own ? own : before + " then " + own;
  } catch (const std::exception&) {
    return "policy";  // a config this build cannot read says nothing of the method
  }
}
}  // namespace

std::string policy_method(const std::string& file) { return policy_method(file, 0); }

int claim_domain() {
  if (const char* env = std::getenv("ROS_DOMAIN_ID"); env != nullptr && *env != '\0')
    return dds::parse_domain_id(env, "ROS_DOMAIN_ID");
  for (int id = 100; id < 200; ++id) {
    const std::string lock = "/tmp/follow_domain_" + std::to_string(id) + ".lock";
    const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) == 0) return id;  // fd stays open: the lock is ours
    if (fd >= 0) ::close(fd);
  }
  throw std::runtime_error("no free DDS domain in 100..199 (more than 100 runs at once?); set ROS_DOMAIN_ID");
}

std::string git_revision() {
  proc::SpawnOptions o;
  o.capture_stdout = true;
  try {
    proc::Child git({"git", "-C", FOLLOW_SOURCE_DIR, "rev-parse", "--short", "HEAD"}, o);
    std::string out = git.read_output(5s);
    git.wait_for(5s);
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
    return out.empty() ? "unknown" : out;
  } catch (const std::exception&) {
    return "unknown";
  }
}

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last.empty() ? "nothing in its log" : last;
}

void set_option(std::vector<std::string>& argv, const std::string& flag, const std::string& value) {
  if (auto it = std::find(argv.begin(), argv.end(), flag); it != argv.end()) argv.erase(it, it + 2);
  argv.insert(argv.end(), {flag, value});
}

void check_policy_file(const std::string& file) {
  proc::SpawnOptions o;
  o.capture_stdout = true;
  proc::Child check({find_executable("a2c_agent", "a2c_agent"), "--mode", "eval", "--check", "--policy", file}, o);
  check.read_output(60s);
  const auto st = check.wait_for(60s);
  if (!st || !st->ok()) std::exit(2);  // a2c_agent said what is wrong on stderr
}

const scenario::Scenario* scenario_of_env(const std::vector<const scenario::Scenario*>& mix, int k) {
  return mix[static_cast<std::size_t>(k) % mix.size()];
}

std::vector<std::string> world_files(const std::vector<const scenario::Scenario*>& mix, int envs) {
  std::vector<std::string> worlds;
  for (int k = 0; k < envs; ++k) worlds.push_back(scenario_of_env(mix, k)->world.file);
  return worlds;
}

std::string mix_name(const std::vector<const scenario::Scenario*>& mix) {
  std::string n;
  for (const auto* s : mix) n += (n.empty() ? "" : "+") + s->name;
  return n;
}

std::string mix_mismatch(const scenario::Scenario& a, const scenario::Scenario& b) {

  if (a.control_period != b.control_period)
    return b.name + "'s control period differs (" + std::to_string(b.control_period) + " s, not " +
           std::to_string(a.control_period) + " s)";
  if (!(a.reward == b.reward)) return b.name + "'s reward differs";
  if (!same_rules(a.termination, b.termination)) return b.name + "'s termination differs";
  return "";
}

namespace {

std::string exact(double v) {  // std::to_string would print 1e-7 as 0.000000
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

ScenarioDraw share_out(const std::vector<std::string>& files, const std::vector<std::string>& names, int envs,
                       const fs::path& dir, const std::string& label) {
  if (files.empty() || files.size() != names.size() || envs < 1) throw std::logic_error("share_out: no scenarios");
  ScenarioDraw d;
  d.label = label;
  d.all_file = fs::absolute(dir / "pool.txt").string();
  scenario::write_pool_file(d.all_file, files, label + ": every scenario of the run");
  const auto n = static_cast<std::size_t>(envs);
  const bool all = files.size() < n;  // too few to share: every environment plays them all
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<std::string> shard_files, shard_names;
    for (std::size_t i = all ? 0 : k; i < files.size(); i += all ? 1 : n) {
      shard_files.push_back(files[i]);
      shard_names.push_back(names[i]);
    }
    d.pool_files.push_back(fs::absolute(dir / ("pool_env" + std::to_string(k) + ".txt")).string());
    scenario::write_pool_file(d.pool_files.back(), shard_files,
                              label + ": environment /env" + std::to_string(k) + "'s episodes each play one of these");
    d.names.push_back(std::move(shard_names));
  }
  return d;
}

const std::string& drawn_scenario(const ScenarioDraw& draw, int env, std::uint64_t seed, std::uint32_t episode) {
  const auto& shard = draw.names.at(static_cast<std::size_t>(env));
  auto rng = episode::component_rng(seed, episode, "orchestrator.scenario");
  return shard[static_cast<std::size_t>(rng() % shard.size())];  // the same with any standard library
}

std::string namespace_list(int envs) {
  std::string list;
  for (int k = 0; k < envs; ++k) list += (k ? ",/env" : "/env") + std::to_string(k);
  return list;
}

NodeSpec plan_recorder(int envs, const fs::path& dir, const fs::path& bag, int domain) {
  return {"bag_recorder", (dir / "logs" / "bag_recorder.log").string(),
          {find_executable("follow_bag", "bag_recorder"), "--out", bag.string(), "--namespace", namespace_list(envs),
           "--domain", std::to_string(domain)}};
}

std::vector<NodeSpec> plan_nodes(const std::vector<const scenario::Scenario*>& mix, int envs, const fs::path& dir,
                                 int domain, double realtime, const PolicyPlan& policy,
                                 const std::vector<std::string>& pool_files, bool record) {
  const scenario::Scenario& first = *mix.front();
  // The field of view the URDF gives the camera, for the judge and the vision followers;
  // its height above the floor, for the tracker's distance.
  const sim::RobotModel robot = sim::load_robot_model(FOLLOW_DEFAULT_URDF);
  const std::string hfov_deg = exact(robot.camera.horizontal_fov * 180.0 / M_PI);
  const auto& r = first.reward;
  const auto& t = first.termination;
  std::vector<NodeSpec> nodes;
  auto add = [&](const std::string& name, const std::string& log, std::vector<std::string> argv) {
    argv.insert(argv.end(), {"--domain", std::to_string(domain)});
    nodes.push_back({name, (dir / "logs" / (log + ".log")).string(), std::move(argv)});
  };
  const std::string all_namespaces = namespace_list(envs);
  for (int k = 0; k < envs; ++k) {
    const std::string ns = "/env" + std::to_string(k);
    const std::string tag = envs == 1 ? "" : "_env" + std::to_string(k);
    const std::string& file = scenario_of_env(mix, k)->file;
    std::vector<std::string> sim = {find_executable("sim_bridge", "sim_bridge"), file, "--namespace", ns};
    if (realtime > 0) sim.insert(sim.end(), {"--realtime", exact(realtime)});
    // A bag of a lockstep run holds every frame: a recorder that falls behind slows the run.
    if (record && realtime <= 0) sim.push_back("--lossless-frames");
    // Watched in real time: the first environment's clock is also the global /clock, for
    // ROS 2 tools with use_sim_time. Lockstep keeps every clock in its namespace.
    if (realtime > 0 && k == 0) sim.push_back("--global-clock");
    const std::string pool = pool_files.empty() ? std::string() : pool_files.at(static_cast<std::size_t>(k));
    if (!pool.empty()) sim.insert(sim.end(), {"--pool", pool});
    if (policy.deploy)  // the robot as a real TIAGo shows itself: its camera and base topics
      sim.insert(sim.end(), {"--width", std::to_string(policy.deploy_width), "--height",
                             std::to_string(policy.deploy_height), "--encoding", "bgr8", "--remap",
                             std::string("camera/image_raw:=") + kTiagoCamera, "--remap",
                             std::string("cmd_vel:=") + kTiagoCmdVel});
    add("sim_bridge", "sim_bridge" + tag, sim);
    std::vector<std::string> actor = {find_executable("actor_driver", "actor_driver"), file, "--namespace", ns};
    if (!pool.empty()) actor.insert(actor.end(), {"--pool", pool});
    add("actor_driver", "actor_driver" + tag, actor);
    std::vector<std::string> judge = {find_executable("reward_monitor", "reward_monitor"),
                                      "--namespace", ns,
                                      "--csv", (dir / "episodes.csv").string(),
                                      "--A", exact(r.A), "--B", exact(r.B), "--C", exact(r.C), "--d", exact(r.d),
                                      "--alpha", episode::to_string(r.alpha),
                                      "--lost-distance", exact(t.lost_distance),
                                      "--lost-steps", std::to_string(t.lost_steps_limit),
                                      "--max-steps", std::to_string(t.max_steps), "--hfov-deg", hfov_deg};
    if (!t.fail_on_collision) judge.push_back("--no-collision-failure");
    add("reward_monitor", "reward_monitor" + tag, judge);
  }
  std::vector<std::string> argv;
  if (policy.deploy) {
    argv = {find_executable("follow_deploy", "follow_deploy"), "--policy", policy.policy_file, "--harness", "/env0",
            "--camera-topic", kTiagoCamera, "--cmd-topic", kTiagoCmdVel};
    argv.insert(argv.end(), policy.deploy_flags.begin(), policy.deploy_flags.end());
    add("policy", "policy", argv);  // a live node: no episode log, its topics are TIAGo's
    return nodes;
  }
  if (!policy.agent_config.empty()) {
    argv = {find_executable("a2c_agent", "a2c_agent"), "--mode", "train", "--out", (dir / "agent").string(),
            "--config", policy.agent_config};
  } else if (!policy.replay_actions.empty()) {
    argv = {find_executable("follow_policies", "baseline_policy"), "--kind", "replay", "--actions",
            policy.replay_actions};
  } else if (!policy.policy_file.empty()) {
    argv = {find_executable("a2c_agent", "a2c_agent"), "--mode", "eval", "--policy", policy.policy_file};
    if (policy.sample) argv.push_back("--sample");
  } else {
    argv = {find_executable("follow_policies", "baseline_policy"), "--kind", policy.kind, "--hfov-deg", hfov_deg};
    if (policy.kind == "tracker")
      argv.insert(argv.end(), {"--camera-height", exact(robot.camera.X_BC.translation().z()), "--start-distance",
                               exact(first.robot_start.behind)});
    if (policy.kind == "safe-oracle") {
      std::string worlds;
      for (const auto& w : world_files(mix, envs)) worlds += (worlds.empty() ? "" : ",") + w;
      argv.insert(argv.end(), {"--world", worlds});
    }
    if (policy.oracle_lead > 0.0) argv.insert(argv.end(), {"--lead", exact(policy.oracle_lead)});
  }
  argv.insert(argv.end(), {"--episode-log", (dir / "actions.jsonl").string(), "--namespace", all_namespaces});
  add("policy", "policy", argv);
  return nodes;
}

}  // namespace follow::orchestrator
