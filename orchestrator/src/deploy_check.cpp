#include "orchestrator/deploy_check.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "orchestrator/launch.hpp"
#include "orchestrator/run.hpp"

namespace follow::orchestrator {
namespace fs = std::filesystem;

namespace {

std::string row(const char* how, const RunSummary& s, double wall_s) {
  char b[512];
  std::snprintf(b, sizeof b, "| %s | %d | %.2f (%.2f-%.2f) | %.1f | %.1f | %.0f s |", how, s.episodes, s.failure_rate,
                s.failure_rate_95.low, s.failure_rate_95.high, s.mean_accumulated_reward, s.mean_length, wall_s);
  return b;
}

std::string causes(const RunSummary& s) {
  std::string c;
  for (const auto& [cause, n] : s.causes) c += (c.empty() ? "" : ", ") + cause + " " + std::to_string(n);
  return c.empty() ? "none" : c;
}

}  // namespace

int run_deploy_check(const scenario::Scenario& scenario, const DeployCheckSettings& d) {
  const int domain = claim_domain();
  RunSettings base;
  base.episodes = d.episodes;
  base.seed = d.seed;
  base.domain = domain;
  base.envs = 1;
  base.heartbeat_timeout = d.heartbeat_timeout;
  base.stall_timeout = d.stall_timeout;
  base.plan.policy_file = d.policy_file;
  const std::string label = fs::path(d.policy_file).filename().string();

  RunSettings live = base;
  live.plan.deploy = true;
  live.plan.deploy_flags = d.deploy_flags;
  live.plan.deploy_width = d.width;
  live.plan.deploy_height = d.height;
  live.realtime = 1.0;
  live.policy = "follow_deploy:" + label;
  live.dir = d.out / "deploy";
  RunSettings lock = base;
  lock.policy = policy_method(d.policy_file) + ":" + label;
  lock.dir = d.out / "lockstep";
  for (const auto* r : {&live, &lock})
    if (fs::exists(r->dir / "episodes.csv"))
      throw std::runtime_error((r->dir / "episodes.csv").string() + " exists: choose a new --out");

  std::vector<RunSummary> done;
  std::vector<double> wall;
  for (const RunSettings* r : {&live, &lock}) {
    std::fprintf(stderr, "orchestrator: deploy-check %s, %s, %d episodes, seed %llu, DDS domain %d, run directory %s\n",
                 scenario.name.c_str(), r->policy.c_str(), r->episodes, static_cast<unsigned long long>(r->seed),
                 domain, r->dir.c_str());
    const auto t0 = std::chrono::steady_clock::now();
    Run run({&scenario}, *r);
    const int rc = run.execute();
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (rc != 0) return rc;
    done.push_back(run.summary());
  }
  std::string flags;
  for (const auto& f : d.deploy_flags) flags += (flags.empty() ? "" : " ") + f;
  std::string md = "# Deploy check: " + scenario.name + ", " + label + "\n\n";
  md += "The same policy file on the same " + std::to_string(d.episodes) + " episodes (seed " + std::to_string(d.seed) +
        "), judged by the same reward monitor:\n\n";
  md += "- **live**: follow_deploy against sim_bridge stepping on its own in real time (factor 1), the camera " +
        std::to_string(d.width) + "x" + std::to_string(d.height) + " bgr8 on " + std::string(kTiagoCamera) + ", commands on " + kTiagoCmdVel + ", the safety layer on" +
        (flags.empty() ? "" : " (flags: `" + flags + "`)") + ";\n";
  md += "- **lockstep**: `orchestrator eval`, a2c_agent stepping the simulator, 128x128 rgb8 frames.\n\n";
  md += "| run | episodes | failure rate (95%) | mean accumulated reward | mean length | wall time |\n";
  md += "|---|---|---|---|---|---|\n";
  md += row("live (follow_deploy)", done[0], wall[0]) + "\n" + row("lockstep (eval)", done[1], wall[1]) + "\n\n";
  md += "Failure causes: live " + causes(done[0]) + "; lockstep " + causes(done[1]) + ".\n";
  std::ofstream(d.out / "deploy_check.md") << md;
  nlohmann::json j;
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& s = done[i];
    j[i == 0 ? "live" : "lockstep"] = {{"episodes", s.episodes},           {"failures", s.failures},
                                        {"failure_rate", s.failure_rate},   {"failure_rate_95", {s.failure_rate_95.low, s.failure_rate_95.high}},
                                        {"mean_accumulated_reward", s.mean_accumulated_reward},
                                        {"mean_length", s.mean_length},     {"wall_s", wall[i]}};
  }
  j["scenario"] = scenario.name;
  j["policy"] = d.policy_file;
  j["seed"] = d.seed;
  j["deploy_flags"] = d.deploy_flags;
  j["camera"] = {d.width, d.height};
  std::ofstream(d.out / "deploy_check.json") << j.dump(2) << "\n";
  std::printf("%s", md.c_str());
  return 0;
}

}  // namespace follow::orchestrator
