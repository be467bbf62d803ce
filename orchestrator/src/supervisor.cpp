#include "orchestrator/supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace follow::orchestrator {

Supervisor::Supervisor(std::vector<std::string> nodes, const std::vector<std::vector<int>>& env_nodes,
                       SupervisorOptions options, Time now)
    : names_(std::move(nodes)), options_(options), restarts_(names_.size(), 0) {
  for (const auto& members : env_nodes) {
    Env e;
    for (int n : members) {
      NodeView v;
      v.node = n;
      v.last_heartbeat = now;
      e.views.push_back(v);
    }
    envs_.push_back(std::move(e));
  }
}

void Supervisor::heard(int env, int node, bool connected, bool reset_done, episode::EpisodeKey key,
                       std::uint32_t step, Time now) {
  for (auto& v : envs_[static_cast<std::size_t>(env)].views) {
    if (v.node != node) continue;
    v.last_heartbeat = now;
    v.heard = connected;
    v.reset_done = reset_done;
    v.key = key;
    v.step = step;
  }
}

bool Supervisor::all_heard() const {
  for (const auto& e : envs_)
    for (const auto& v : e.views)
      if (!v.heard) return false;
  return true;
}

EnvCommand Supervisor::advance(int env, Time now) {
  auto& e = envs_[static_cast<std::size_t>(env)];
  return e.sequencer.advance(now, e.views);
}

std::string Supervisor::names_of(const std::vector<int>& nodes) const {
  std::string names;
  for (int n : nodes) names += (names.empty() ? "" : " and ") + name(n);
  return names;
}

Decision Supervisor::check(Time now, const std::vector<std::string>& exited) {
  // A node that died or went silent.
  for (std::size_t n = 0; n < names_.size(); ++n) {
    if (!exited[n].empty()) return restart({static_cast<int>(n)}, false, exited[n], now);
    Time last = Time::min();
    for (const auto& e : envs_)
      for (const auto& v : e.views)
        if (v.node == static_cast<int>(n)) last = std::max(last, v.last_heartbeat);
    if (last != Time::min() && now - last > options_.heartbeat_timeout) {
      char why[64];
      std::snprintf(why, sizeof why, "no heartbeat for %g s", options_.heartbeat_timeout.count());
      return restart({static_cast<int>(n)}, true, why, now);
    }
  }
  Decision stalls;
  for (std::size_t k = 0; k < envs_.size(); ++k) {
    auto& e = envs_[k];
    auto& s = e.sequencer;
    if (s.phase() == Phase::kResetting && now - s.reset_since() > 2 * options_.stall_timeout) {
      // A node that still sends heartbeats but has not handled the RESET within twice the
      // stall timeout (twice: a node paused by the system for a stall timeout, whose
      // episode was reset meanwhile, gets as long again to catch up).
      for (const auto& v : e.views) {
        if (v.reset_done && v.key == s.key()) continue;
        if (now - v.last_heartbeat > options_.alive_window) continue;
        char why[160];
        const std::string reports = v.reset_done ? "episode " + std::to_string(v.key.episode) + " attempt " +
                                                       std::to_string(v.key.attempt)
                                                 : std::string("no RESET handled");
        std::snprintf(why, sizeof why, "did not handle the RESET within %.0f s (it reports %s)",
                      2 * options_.stall_timeout.count(), reports.c_str());
        return restart({v.node}, true, why, now);
      }
    }
    if (!s.stalled(now, e.views, options_.stall_timeout)) continue;
    // Where each node stands names the one the others wait for.
    std::string why = "no step for " + std::to_string(std::lround(options_.stall_timeout.count())) + " s (steps:";
    for (const auto& v : e.views) why += " " + name(v.node) + " " + std::to_string(v.step);
    why += ")";
    if (s.stalls() >= options_.stalls_before_restart) {
      // Retries that stall as well: the nodes are alive and handle RESETs, but their
      // messages no longer reach each other. Every node of the environment restarts.
      std::vector<int> nodes;
      for (const auto& v : e.views) nodes.push_back(v.node);
      s.clear_stalls();
      return restart(nodes, true,
                     "stalled " + std::to_string(options_.stalls_before_restart) + " times in one episode, " + why, now);
    }
    stalls.retries.push_back({static_cast<int>(k), s.key(), "", "stalled, " + why});
    s.retry(now);
  }
  return stalls;
}

Decision Supervisor::restart(std::vector<int> nodes, bool kill, const std::string& why, Time now) {
  Decision d;
  d.restart = nodes;
  d.kill = kill;
  d.why = why;
  const std::string names = names_of(nodes);
  for (std::size_t k = 0; k < envs_.size(); ++k) {
    auto& e = envs_[k];
    if (e.sequencer.phase() == Phase::kIdle) continue;
    const bool involved = std::any_of(e.views.begin(), e.views.end(), [&](const NodeView& v) {
      return std::find(nodes.begin(), nodes.end(), v.node) != nodes.end();
    });
    if (!involved) continue;
    d.retries.push_back({static_cast<int>(k), e.sequencer.key(), names, why});
    e.sequencer.retry(now);
  }
  for (int n : nodes)
    if (++restarts_[static_cast<std::size_t>(n)] > options_.max_restarts && d.fail.empty())
      d.fail = name(n) + " failed more than " + std::to_string(options_.max_restarts) + " times";
  return d;
}

void Supervisor::spawned(const std::vector<int>& nodes, Time now) {
  for (auto& e : envs_)
    for (auto& v : e.views)
      if (std::find(nodes.begin(), nodes.end(), v.node) != nodes.end()) {
        const int n = v.node;
        v = NodeView{};
        v.node = n;
        v.last_heartbeat = now;
      }
}

void Supervisor::mended(Time now) {
  for (auto& e : envs_) e.sequencer.restart_clocks(now);
}

}  // namespace follow::orchestrator
