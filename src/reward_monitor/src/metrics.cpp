#include "reward_monitor/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace follow::reward {

void MetricsAccumulator::reset(const EpisodeId& id) {
  m_ = EpisodeMetrics{};
  m_.id = id;
  m_.closest_approach = std::numeric_limits<double>::infinity();
  distance_error_sum_ = 0.0;
  in_view_ = in_band_ = lost_streak_ = 0;
  reacquire_sum_ = 0;
}

void MetricsAccumulator::add(const RewardTerms& terms, const Verdict& verdict) {
  m_.accumulated_reward += terms.reward;
  m_.length = verdict.step;
  distance_error_sum_ += std::abs(terms.distance - params_.ideal_distance);
  m_.closest_approach = std::min(m_.closest_approach, terms.distance);
  if (terms.distance < params_.too_close) ++m_.steps_too_close;
  if (verdict.person_in_view) {
    ++in_view_;
    if (terms.distance >= params_.band_low && terms.distance <= params_.band_high) ++in_band_;
    if (lost_streak_ > 0) {  // seen again after losing sight
      ++m_.reacquisitions;
      reacquire_sum_ += lost_streak_;
      m_.max_reacquire_steps = std::max(m_.max_reacquire_steps, lost_streak_);
      lost_streak_ = 0;
    }
  } else {
    ++lost_streak_;
  }
  m_.failed = verdict.status == Status::kFailure;
  m_.cause = verdict.cause;
}

EpisodeMetrics MetricsAccumulator::result() const {
  EpisodeMetrics out = m_;
  if (out.length > 0) {
    out.mean_distance_error = distance_error_sum_ / out.length;
    out.in_view_fraction = static_cast<double>(in_view_) / out.length;
    out.in_band_fraction = static_cast<double>(in_band_) / out.length;
  } else {
    out.closest_approach = 0.0;
  }
  if (out.reacquisitions > 0)
    out.mean_reacquire_steps = static_cast<double>(reacquire_sum_) / out.reacquisitions;
  return out;
}

}  // namespace follow::reward
