#include "orchestrator/run_dir.hpp"

#include <nlohmann/json.hpp>

#include <sstream>
#include <stdexcept>

namespace follow::orchestrator {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

Json parse_file(const fs::path& file) {
  try {
    return Json::parse(read_text(file));
  } catch (const Json::exception& e) {
    throw std::runtime_error(file.string() + ": not JSON (" + e.what() + ")");
  }
}

// The value of `key`, of the type asked for; a missing key or another type names both.
template <class T>
T get(const Json& j, const char* key, const fs::path& file) {
  const auto it = j.find(key);
  if (it == j.end()) throw std::runtime_error(file.string() + ": no \"" + key + "\" (not a run directory?)");
  try {
    return it->get<T>();
  } catch (const Json::exception&) {
    throw std::runtime_error(file.string() + ": \"" + key + "\" is " + it->type_name() + ", not what a run writes");
  }
}

void write_atomically(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << text << "\n";
    if (!out.flush()) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  fs::rename(tmp, file);
}

}  // namespace

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_config(const fs::path& dir, const RunConfig& c) {
  Json j;
  j["scenario"] = c.scenario;
  j["scenario_file"] = c.scenario_file;
  j["world"] = c.world;
  j["policy"] = c.policy;
  j["episodes"] = c.episodes;
  j["envs"] = c.envs;
  j["seed"] = c.seed;
  j["control_period"] = c.control_period;
  j["realtime"] = c.realtime;
  j["domain"] = c.domain;
  j["reward"] = {{"A", c.reward.A}, {"B", c.reward.B}, {"C", c.reward.C}, {"d", c.reward.d}, {"alpha", episode::to_string(c.reward.alpha)}};
  j["termination"] = {{"lost_distance", c.termination.lost_distance},
                      {"lost_steps", c.termination.lost_steps_limit},
                      {"max_steps", c.termination.max_steps}};
  j["mix"] = c.mix;
  if (!c.pool.empty()) j["pool"] = c.pool;
  if (!c.agent_config.empty()) j["agent_config"] = c.agent_config;
  j["git_revision"] = c.git_revision;
  j["version"] = c.version;
  write_atomically(dir / "config.json", j.dump());
}

RunConfig read_config(const fs::path& dir) {
  const fs::path file = dir / "config.json";
  const Json j = parse_file(file);
  RunConfig c;
  c.scenario = get<std::string>(j, "scenario", file);
  c.scenario_file = get<std::string>(j, "scenario_file", file);
  c.world = get<std::string>(j, "world", file);
  c.policy = get<std::string>(j, "policy", file);
  c.episodes = get<int>(j, "episodes", file);
  c.envs = get<int>(j, "envs", file);
  c.seed = get<std::uint64_t>(j, "seed", file);
  c.control_period = get<double>(j, "control_period", file);
  c.realtime = get<double>(j, "realtime", file);
  c.domain = get<int>(j, "domain", file);
  if (j.contains("mix")) c.mix = get<std::vector<std::string>>(j, "mix", file);
  if (j.contains("pool")) c.pool = get<std::string>(j, "pool", file);
  if (j.contains("agent_config")) c.agent_config = get<std::string>(j, "agent_config", file);
  if (j.contains("git_revision")) c.git_revision = get<std::string>(j, "git_revision", file);
  return c;
}

void write_throughput(const fs::path& dir, const Throughput& t) {
  Json j;
  j["envs"] = t.envs;
  j["episodes"] = t.episodes;
  j["steps"] = t.steps;
  j["seconds"] = t.seconds;
  j["steps_per_second"] = t.seconds > 0 ? static_cast<double>(t.steps) / t.seconds : 0.0;
  if (t.steps > 0 && !t.cpu_seconds.empty()) {
    Json cpu = Json::object();
    double all = 0.0;
    for (const auto& [node, s] : t.cpu_seconds) {
      cpu[node] = 1000.0 * s / static_cast<double>(t.steps);
      all += s;
    }
    cpu["all"] = 1000.0 * all / static_cast<double>(t.steps);
    j["cpu_ms_per_step"] = cpu;
    j["cores"] = t.cores;
    // The share of the machine's cores the run kept busy over its stepping.
    if (t.seconds > 0 && t.cores > 0) j["cpu_busy"] = all / (t.seconds * t.cores);
  }
  write_atomically(dir / "throughput.json", j.dump());
}

double read_steps_per_second(const fs::path& dir) {
  const fs::path file = dir / "throughput.json";
  return get<double>(parse_file(file), "steps_per_second", file);
}

std::map<std::string, double> read_cpu_ms_per_step(const fs::path& dir) {
  const fs::path file = dir / "throughput.json";
  const Json j = parse_file(file);
  if (!j.contains("cpu_ms_per_step")) return {};
  return get<std::map<std::string, double>>(j, "cpu_ms_per_step", file);
}

RunLog::RunLog(const fs::path& file) : out_(file, std::ios::app) {
  if (!out_) throw std::runtime_error(file.string() + ": cannot open for appending");
}

void RunLog::write(const std::string& line) { out_ << line << "\n" << std::flush; }

void RunLog::retry(const std::string& env, std::uint32_t episode, std::uint32_t attempt, const std::string& node,
                   const std::string& reason) {
  Json j;
  j["event"] = "retry";
  j["env"] = env;
  j["episode"] = episode;
  j["attempt"] = attempt;
  j["node"] = node;
  j["reason"] = reason;
  write(j.dump());
}

void RunLog::restart(const std::string& node, const std::string& reason) {
  Json j;
  j["event"] = "restart";
  j["node"] = node;
  j["reason"] = reason;
  write(j.dump());
}

void RunLog::episode(const std::string& env, std::uint32_t episode, std::uint32_t attempt, std::uint32_t length,
                     bool failed, double accumulated_reward) {
  Json j;
  j["event"] = "episode";
  j["env"] = env;
  j["episode"] = episode;
  j["attempt"] = attempt;
  j["length"] = length;
  j["failed"] = failed;
  j["accumulated_reward"] = accumulated_reward;
  write(j.dump());
}

int count_retries(const std::string& run_log) {
  std::ifstream in(run_log);
  std::string line;
  int n = 0, number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    Json j;
    try {
      j = Json::parse(line);
    } catch (const Json::exception&) {
      // A line cut short as the run was killed is the last one: what came before counts.
      if (in.peek() == std::char_traits<char>::eof()) break;
      throw std::runtime_error(run_log + ":" + std::to_string(number) + ": not a JSON object");
    }
    n += j.value("event", "") == "retry";
  }
  return n;
}

std::uint32_t checkpoint_episodes(const std::string& checkpoint) {
  const fs::path side = fs::path(checkpoint).replace_extension(".json");
  return get<std::uint32_t>(parse_file(side), "episodes", side);
}

std::uint64_t checkpoint_steps(const std::string& checkpoint) {
  const fs::path side = fs::path(checkpoint).replace_extension(".json");
  return get<std::uint64_t>(parse_file(side), "env_steps", side);
}

std::vector<FinishedStage> read_stages(const fs::path& file, const std::string& recipe) {
  std::vector<FinishedStage> stages;
  if (!fs::exists(file)) return stages;
  const Json j = parse_file(file);
  if (get<std::string>(j, "recipe", file) != recipe)
    throw std::runtime_error(file.string() + ": not a record of recipe " + recipe + ": choose a new --out");
  for (const Json& s : get<Json>(j, "stages", file)) {
    FinishedStage f;
    f.name = get<std::string>(s, "name", file);
    f.out = get<std::string>(s, "out", file);
    f.command = get<std::string>(s, "command", file);
    f.env_steps = get<std::uint64_t>(s, "env_steps", file);
    stages.push_back(std::move(f));
  }
  return stages;
}

void write_stages(const fs::path& file, const std::string& recipe, const std::vector<FinishedStage>& stages) {
  Json list = Json::array();
  for (const auto& f : stages)
    list.push_back({{"name", f.name}, {"out", f.out}, {"env_steps", f.env_steps}, {"command", f.command}});
  write_atomically(file, Json{{"recipe", recipe}, {"stages", list}}.dump(2));
}

}  // namespace follow::orchestrator
