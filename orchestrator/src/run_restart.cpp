// Run::Impl's restarts: the supervisor's decisions carried out (episodes abandoned and run
// again, nodes killed and started again once the survivors have let go of them), and the
// settled start of a node under DDS-Security.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <map>
#include <utility>

#include "follow_dds/shm.hpp"
#include "follow_node/shutdown.hpp"
#include "run_impl.hpp"

namespace follow::orchestrator {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

void Run::Impl::spawn_settled(Proc& p, bool settle) {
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

void Run::Impl::remove_stale_shm(const char* whose) {
  const auto stale = dds::remove_stale_shm();
  if (stale.segments + stale.ports > 0)
    std::fprintf(stderr, "orchestrator: removed %d shared-memory segment(s) and %d port(s) (%.1f MB) that %s left in /dev/shm\n",
                 stale.segments, stale.ports, static_cast<double>(stale.bytes) / 1e6, whose);
}

void Run::Impl::carry_out(const Decision& d) {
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

void Run::Impl::forget_dead(const std::vector<int>& dead, const std::string& names) {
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

}  // namespace follow::orchestrator
