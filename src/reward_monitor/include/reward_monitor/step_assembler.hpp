#pragma once
// Pairs the robot's pose, the person's pose and the step's contacts by simulation time.
// Parts carrying different times are never mixed: a step is complete only when every
// part for exactly that time has arrived; parts of a time that a later complete step
// overtook, parts older than the last step handed out, and repeats are counted, not used.
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>

#include "reward_monitor/judge.hpp"
#include "reward_monitor/reward.hpp"

namespace follow::reward {

/// Simulation time in nanoseconds.
using SimTime = std::int64_t;

struct AssembledStep {
  SimTime time = 0;
  Pose2 X_WR;
  Pose2 X_WH;
  Contact contact = Contact::kNone;
};

struct AssemblerCounts {
  std::uint64_t incomplete_dropped = 0;  ///< times overtaken before all parts came
  std::uint64_t stale = 0;               ///< parts older than the last step handed out
  std::uint64_t repeated = 0;            ///< a part that came twice for one time
  std::uint64_t overflow = 0;            ///< oldest times dropped past max_pending
};

class StepAssembler {
 public:
  explicit StepAssembler(std::size_t max_pending = 64) : max_pending_(max_pending) {}
  void add_robot(SimTime t, const Pose2& X_WR);
  void add_person(SimTime t, const Pose2& X_WH);
  void add_contact(SimTime t, Contact contact);
  /// The oldest complete step; incomplete steps older than it are dropped and counted.
  std::optional<AssembledStep> pop();
  /// Forgets everything pending (a new episode), keeping the counts.
  void clear();
  const AssemblerCounts& counts() const { return counts_; }
  std::size_t pending() const { return pending_.size(); }

 private:
  struct Partial {
    std::optional<Pose2> robot;
    std::optional<Pose2> person;
    std::optional<Contact> contact;
    bool complete() const { return robot && person && contact; }
  };
  Partial* slot(SimTime t);
  template <class T>
  void put(std::optional<T>& field, const T& value);

  std::size_t max_pending_;
  std::map<SimTime, Partial> pending_;
  std::optional<SimTime> last_popped_;
  AssemblerCounts counts_;
};

}  // namespace follow::reward
