#include "orchestrator/staged.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <unistd.h>

#include "follow_dds/process.hpp"
#include "follow_node/shutdown.hpp"
#include "orchestrator/launch.hpp"

namespace follow::orchestrator {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string joined(const std::vector<std::string>& w) {
  std::string s;
  for (const auto& x : w) s += (s.empty() ? "" : " ") + x;
  return s;
}

json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": not JSON (" + e.what() + ")");
  }
}

// The environment steps a stage's last checkpoint counts.
long checkpoint_steps(const fs::path& stage_dir) {
  const fs::path side = stage_dir / "agent" / "latest.json";
  const json j = read_json(side);
  if (!j.contains("env_steps") || !j["env_steps"].is_number_integer())
    throw std::runtime_error(side.string() + ": no env_steps");
  return j["env_steps"].get<long>();
}

// A string member of `j`, "" when absent or not a string.
std::string text_of(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : "";
}

void write_record(const fs::path& file, const json& record) {
  const fs::path tmp = file.string() + ".tmp";
  std::ofstream(tmp) << record.dump(2) << "\n";
  fs::rename(tmp, file);
}

}  // namespace

int run_staged_recipe(const Recipe& r, const std::vector<std::string>& user, const FlagArity& arity) {
  const std::vector<StagePlan> plans = plan_stages(r, user, arity);
  const fs::path root = fs::path(plans.front().out).parent_path();
  const fs::path record_file = root / "stages.json";
  json record = {{"recipe", r.name}, {"stages", json::array()}};
  if (fs::exists(record_file)) {
    record = read_json(record_file);
    const auto stages = record.find("stages");
    if (text_of(record, "recipe") != r.name || stages == record.end() || !stages->is_array())
      throw std::runtime_error(record_file.string() + ": not a record of recipe " + r.name + ": choose a new --out");
  }
  const auto finished = [&](const std::string& name) {
    for (const auto& s : record["stages"])
      if (s.is_object() && text_of(s, "name") == name) return true;
    return false;
  };
  // Everything is checked before anything starts.
  for (const auto& p : plans)
    if (!finished(p.name) && fs::exists(fs::path(p.out) / "episodes.csv"))
      throw std::runtime_error(p.out + ": a stage an earlier run left unfinished (" + record_file.string() +
                               " does not list it); continue it by hand with `orchestrator train --resume " + p.out +
                               "/agent/latest.pt ...` into a new --out, or choose a new --out");
  long total = 0;
  for (const auto& p : plans) total += p.steps;
  std::fprintf(stderr, "orchestrator: recipe %s, %s: %s\n", r.name.c_str(), r.method.c_str(), r.summary.c_str());
  for (std::size_t k = 0; k < plans.size(); ++k)
    std::fprintf(stderr, "orchestrator: stage %zu of %zu, %s: %ld steps%s, in %s\n", k + 1, plans.size(),
                 plans[k].name.c_str(), plans[k].steps, k == 0 ? "" : ", resumed from the last checkpoint of the one before",
                 plans[k].out.c_str());
  int worlds = 0;
  for (const auto& p : plans)
    for (std::size_t i = 0; i + 1 < p.args.size(); ++i)
      if (p.args[i] == "--train-worlds") worlds = std::atoi(p.args[i + 1].c_str());
  std::fprintf(stderr, "orchestrator: %s on a 2-core machine like ours\n", duration_estimate(r, total, worlds).c_str());

  fs::create_directories(root);
  node::install_shutdown_handlers();
  const std::string self = proc::executable_dir() + "/orchestrator";
  std::string checkpoint;
  long steps_before = 0;
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const StagePlan& p = plans[k];
    const fs::path dir(p.out);
    if (finished(p.name)) {
      std::fprintf(stderr, "orchestrator: stage %zu of %zu, %s: finished by an earlier run (%s), not run again\n", k + 1,
                   plans.size(), p.name.c_str(), record_file.c_str());
    } else {
      // The worlds of the stage before, when it drew from as many: the same files, not made again.
      if (k > 0) {
        const fs::path before = fs::path(plans[k - 1].out) / "worlds";
        if (fs::exists(before / "index.csv") && !fs::exists(dir / "worlds")) {
          fs::create_directories(dir);
          fs::copy(before, dir / "worlds", fs::copy_options::recursive);
        }
      }
      std::vector<std::string> argv = {self, "train"};
      const auto words = stage_command(p, checkpoint, steps_before);
      argv.insert(argv.end(), words.begin(), words.end());
      const std::string command = "orchestrator train " + joined(words);
      std::fprintf(stderr, "orchestrator: stage %zu of %zu, %s: %s\n", k + 1, plans.size(), p.name.c_str(), command.c_str());
      proc::SpawnOptions so;
      so.env = {"FOLLOW_PARENT_PID=" + std::to_string(getpid())};
      proc::Child child(argv, so);
      bool forwarded = false;
      std::optional<proc::ExitStatus> status;
      while (!(status = child.wait_for(std::chrono::milliseconds(200)))) {
        if (node::shutdown_requested() && !forwarded) {
          child.signal(SIGINT);  // it finishes its episode's bookkeeping and keeps its checkpoint
          forwarded = true;
        }
      }
      if (!status->ok()) {
        std::fprintf(stderr, "orchestrator: recipe %s: stage %s %s; %s keeps what it made, and %s what finished\n",
                     r.name.c_str(), p.name.c_str(), status->describe().c_str(), p.out.c_str(), record_file.c_str());
        return node::shutdown_requested() ? 130 : status->exited() ? status->code : 1;
      }
      record["stages"].push_back({{"name", p.name},
                                  {"out", p.out},
                                  {"env_steps", checkpoint_steps(dir)},
                                  {"command", command}});
      write_record(record_file, record);
    }
    checkpoint = (dir / "agent" / "latest.pt").string();
    steps_before = checkpoint_steps(dir);
  }
  const std::string policy = plans.back().out + "/agent/policy.pt";
  std::fprintf(stderr, "orchestrator: recipe %s trained: %s (%s), %ld environment steps in all\n", r.name.c_str(),
               policy.c_str(), policy_method(policy).c_str(), steps_before);
  return 0;
}

}  // namespace follow::orchestrator
