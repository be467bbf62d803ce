#pragma once
// The reward monitor's whole logic, without middleware: episode control, pairing of the
// parts of each step by time, Eq. 1, termination and metrics.
//
// Protocol: after reset(), the first complete step is the episode's initial state (what
// the simulator publishes on START, the policy's first observation). It is reported as
// step 0, not judged and not accumulated, so that every observation gets an answer.
// Each later complete step is one control step, judged in time order.
#include <optional>
#include <vector>

#include "reward_monitor/judge.hpp"
#include "reward_monitor/metrics.hpp"
#include "reward_monitor/reward.hpp"
#include "reward_monitor/step_assembler.hpp"

namespace follow::reward {

struct MonitorParams {
  RewardParams reward;
  TerminationParams termination;
  MetricsParams metrics;
};

enum class MonitorState { kIdle, kWaitingInitial, kRunning, kFinished };
const char* to_string(MonitorState state);

struct StepOutcome {
  SimTime time = 0;
  bool initial = false;  ///< the initial state: geometry only, reward terms zero
  RewardTerms terms;
  Verdict verdict;
  /// Set on the step that ended the episode.
  std::optional<EpisodeMetrics> metrics;
};

class EpisodeMonitor {
 public:
  explicit EpisodeMonitor(const MonitorParams& params);
  /// Begins episode `id`: forgets all pending parts and the previous episode.
  void reset(const EpisodeId& id);
  /// Abandons the episode in progress (it is discarded, not finished).
  void stop();

  StepAssembler& parts() { return assembler_; }
  /// Judges every step whose parts are complete, in time order.
  std::vector<StepOutcome> poll();

  MonitorState state() const { return state_; }
  const EpisodeId& episode() const { return id_; }
  int steps() const { return judge_.last().step; }
  const MonitorParams& params() const { return params_; }

 private:
  MonitorParams params_;
  EpisodeJudge judge_;
  MetricsAccumulator metrics_;
  StepAssembler assembler_;
  MonitorState state_ = MonitorState::kIdle;
  EpisodeId id_;
};

}  // namespace follow::reward
