#include "orchestrator/staged.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <unistd.h>

#include "follow_dds/process.hpp"
#include "follow_node/shutdown.hpp"
#include "orchestrator/launch.hpp"
#include "orchestrator/procedural.hpp"
#include "orchestrator/run_dir.hpp"

namespace follow::orchestrator {
namespace fs = std::filesystem;

namespace {

std::string joined(const std::vector<std::string>& w) {
  std::string s;
  for (const auto& x : w) s += (s.empty() ? "" : " ") + x;
  return s;
}

}  // namespace

int run_staged_recipe(const Recipe& r, const std::vector<std::string>& user, const FlagArity& arity) {
  const std::vector<StagePlan> plans = plan_stages(r, user, arity);
  const fs::path root = fs::path(plans.front().out).parent_path();
  const fs::path record_file = root / "stages.json";
  std::vector<FinishedStage> record = read_stages(record_file, r.name);
  const auto finished = [&](const std::string& name) {
    return std::any_of(record.begin(), record.end(), [&](const FinishedStage& f) { return f.name == name; });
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
  std::string family = "rooms-v1";
  for (const auto& p : plans)
    for (std::size_t i = 0; i + 1 < p.args.size(); ++i) {
      if (p.args[i] == "--train-worlds") worlds = std::atoi(p.args[i + 1].c_str());
      if (p.args[i] == "--family") family = p.args[i + 1];
    }
  if (train_worlds_cached(family, worlds)) worlds = 0;  // the estimate counts no time for cached worlds
  std::fprintf(stderr, "orchestrator: %s on a 2-core machine like ours\n", duration_estimate(r, total, worlds).c_str());

  fs::create_directories(root);
  node::install_shutdown_handlers();
  const std::string self = proc::executable_dir() + "/orchestrator";
  std::string checkpoint;
  std::uint64_t steps_before = 0;
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const StagePlan& p = plans[k];
    const fs::path dir(p.out);
    const bool earlier = finished(p.name);
    std::string command;
    if (earlier) {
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
      command = "orchestrator train " + joined(words);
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
    }
    checkpoint = (dir / "agent" / "latest.pt").string();
    steps_before = checkpoint_steps(checkpoint);
    if (!earlier) {
      record.push_back({p.name, p.out, command, steps_before});
      write_stages(record_file, r.name, record);
    }
  }
  const std::string policy = plans.back().out + "/agent/policy.pt";
  std::fprintf(stderr, "orchestrator: recipe %s trained: %s (%s), %llu environment steps in all\n", r.name.c_str(),
               policy.c_str(), policy_method(policy).c_str(), static_cast<unsigned long long>(steps_before));
  return 0;
}

}  // namespace follow::orchestrator
