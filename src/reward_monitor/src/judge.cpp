#include "reward_monitor/judge.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace follow::reward {

void validate(const TerminationParams& p) {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (!(p.lost_distance > 0.0)) bad("lost_distance must be > 0 m, got " + std::to_string(p.lost_distance));
  if (!(p.camera_hfov > 0.0 && p.camera_hfov < 2.0 * M_PI))
    bad("camera_hfov must be in (0, 2 pi) rad, got " + std::to_string(p.camera_hfov));
  if (p.lost_steps_limit < 1) bad("lost_steps_limit must be >= 1, got " + std::to_string(p.lost_steps_limit));
  if (p.max_steps < 1) bad("max_steps must be >= 1, got " + std::to_string(p.max_steps));
}

EpisodeJudge::EpisodeJudge(const TerminationParams& params) : params_(params) {
  validate(params_);
}

void EpisodeJudge::reset() { last_ = Verdict{}; }

bool EpisodeJudge::in_view(const RewardTerms& terms) const {
  return terms.distance <= params_.lost_distance && std::abs(terms.bearing) <= 0.5 * params_.camera_hfov;
}

Verdict EpisodeJudge::judge(const RewardTerms& terms, Contact contact) {
  if (last_.finished()) return last_;
  Verdict v;
  v.step = last_.step + 1;
  v.person_in_view = in_view(terms);
  v.lost_steps = v.person_in_view ? 0 : last_.lost_steps + 1;
  if (params_.fail_on_collision && contact != Contact::kNone) {
    v.status = Status::kFailure;
    v.cause = contact == Contact::kPerson     ? Cause::kCollisionPerson
              : contact == Contact::kObstacle ? Cause::kCollisionObstacle
                                              : Cause::kCollisionWall;
  } else if (v.lost_steps >= params_.lost_steps_limit) {
    v.status = Status::kFailure;
    v.cause = Cause::kPersonLost;
  } else if (v.step >= params_.max_steps) {
    v.status = Status::kSuccess;
    v.cause = Cause::kStepLimit;
  }
  last_ = v;
  return v;
}

Verdict EpisodeJudge::abort() {
  if (!last_.finished()) {
    last_.status = Status::kFailure;
    last_.cause = Cause::kAborted;
  }
  return last_;
}

}  // namespace follow::reward
