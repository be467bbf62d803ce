#include "reward_monitor/episode_monitor.hpp"

namespace follow::reward {

const char* to_string(MonitorState state) {
  switch (state) {
    case MonitorState::kIdle: return "idle";
    case MonitorState::kWaitingInitial: return "waiting_initial";
    case MonitorState::kRunning: return "running";
    case MonitorState::kFinished: return "finished";
  }
  return "unknown";
}

EpisodeMonitor::EpisodeMonitor(const MonitorParams& params)
    : params_(params), judge_(params.termination), metrics_(params.metrics) {}

void EpisodeMonitor::reset(const EpisodeId& id) {
  id_ = id;
  judge_.reset();
  metrics_.reset(id);
  assembler_.clear();
  state_ = MonitorState::kWaitingInitial;
}

void EpisodeMonitor::stop() {
  assembler_.clear();
  state_ = MonitorState::kIdle;
}

std::vector<StepOutcome> EpisodeMonitor::poll() {
  std::vector<StepOutcome> out;
  while (auto step = assembler_.pop()) {
    if (state_ == MonitorState::kWaitingInitial) {
      state_ = MonitorState::kRunning;  // the initial state: reported, never judged
      StepOutcome o;
      o.time = step->time;
      o.initial = true;
      const RewardTerms geometry = compute_reward(params_.reward, step->X_WR, step->X_WH);
      o.terms.distance = geometry.distance;
      o.terms.bearing = geometry.bearing;
      o.terms.alpha = geometry.alpha;
      o.verdict.person_in_view = judge_.in_view(geometry);
      out.push_back(o);
      continue;
    }
    if (state_ != MonitorState::kRunning) continue;  // idle or finished: nothing to judge
    StepOutcome o;
    o.time = step->time;
    o.terms = compute_reward(params_.reward, step->X_WR, step->X_WH);
    o.verdict = judge_.judge(o.terms, step->contact);
    metrics_.add(o.terms, o.verdict);
    if (o.verdict.finished()) {
      o.metrics = metrics_.result();
      state_ = MonitorState::kFinished;
    }
    out.push_back(o);
  }
  return out;
}

}  // namespace follow::reward
