#pragma once
// The robot's pose, the person's pose and the step's contacts, paired by simulation time
// with the workspace's one stamp pairer (follow_episode/stamp_pairer.hpp): parts carrying
// different times are never mixed; overtaken steps, stale parts and repeats are counted.
#include <cstddef>
#include <cstdint>
#include <optional>

#include "follow_episode/stamp_pairer.hpp"
#include "reward_monitor/judge.hpp"
#include "reward_monitor/reward.hpp"

namespace follow::reward {

using episode::SimTime;
using AssemblerCounts = episode::PairerCounts;

struct AssembledStep {
  SimTime time = 0;
  Pose2 X_WR;
  Pose2 X_WH;
  Contact contact = Contact::kNone;
};

class StepAssembler {
 public:
  explicit StepAssembler(std::size_t max_pending = 64) : pairer_(max_pending) {}
  void add_robot(SimTime t, const Pose2& X_WR) { pairer_.add<0>(t, X_WR); }
  void add_person(SimTime t, const Pose2& X_WH) { pairer_.add<1>(t, X_WH); }
  void add_contact(SimTime t, Contact contact) { pairer_.add<2>(t, contact); }
  /// The oldest complete step; incomplete steps older than it are dropped and counted.
  std::optional<AssembledStep> pop() {
    auto s = pairer_.pop();
    if (!s) return std::nullopt;
    return AssembledStep{s->time, *std::get<0>(s->parts), *std::get<1>(s->parts), *std::get<2>(s->parts)};
  }
  /// Forgets everything pending (a new episode), keeping the counts.
  void clear() { pairer_.clear(); }
  const AssemblerCounts& counts() const { return pairer_.counts(); }
  std::size_t pending() const { return pairer_.pending(); }

 private:
  episode::StampPairer<Pose2, Pose2, Contact> pairer_;
};

}  // namespace follow::reward
