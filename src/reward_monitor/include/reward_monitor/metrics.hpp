#pragma once
// Per-episode metrics: the paper's three (accumulated reward, episode length, failed)
// and what a person-following user also wants to know.
#include <cstdint>
#include <string>

#include "reward_monitor/judge.hpp"
#include "reward_monitor/reward.hpp"

namespace follow::reward {

struct EpisodeId {
  std::uint32_t episode = 0;
  std::uint32_t attempt = 0;
  std::uint64_t seed = 0;
  std::string scenario;
};

struct EpisodeMetrics {
  EpisodeId id;
  double accumulated_reward = 0.0;  ///< sum of Eq. 1 over the episode
  int length = 0;                   ///< steps until the episode ended
  bool failed = false;
  Cause cause = Cause::kNone;
  double mean_distance_error = 0.0; ///< mean |distance - d|, m
  double in_view_fraction = 0.0;    ///< share of steps with the person in view
  double in_band_fraction = 0.0;    ///< share of steps in view and within [band_low, band_high]
  double closest_approach = 0.0;    ///< m
  int steps_too_close = 0;          ///< steps closer than too_close
  int reacquisitions = 0;           ///< times the person was seen again after being lost
  double mean_reacquire_steps = 0.0;
  int max_reacquire_steps = 0;
};

struct MetricsParams {
  double ideal_distance = 2.0;  ///< d of Eq. 1, m
  double band_low = 1.5;        ///< m
  double band_high = 2.5;       ///< m
  double too_close = 0.8;       ///< m
};

class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(const MetricsParams& params = {}) : params_(params) {}
  void reset(const EpisodeId& id);
  /// Adds one judged step.
  void add(const RewardTerms& terms, const Verdict& verdict);
  /// The metrics so far (final once the verdict finished the episode).
  EpisodeMetrics result() const;

 private:
  MetricsParams params_;
  EpisodeMetrics m_;
  double distance_error_sum_ = 0.0;
  int in_view_ = 0;
  int in_band_ = 0;
  int lost_streak_ = 0;
  long reacquire_sum_ = 0;
};

}  // namespace follow::reward
