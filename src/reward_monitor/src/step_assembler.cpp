#include "reward_monitor/step_assembler.hpp"

namespace follow::reward {

StepAssembler::Partial* StepAssembler::slot(SimTime t) {
  if (last_popped_ && t <= *last_popped_) {
    ++counts_.stale;
    return nullptr;
  }
  Partial* p = &pending_[t];
  while (pending_.size() > max_pending_) {
    const bool evicting_new = pending_.begin()->first == t;
    pending_.erase(pending_.begin());
    ++counts_.overflow;
    if (evicting_new) return nullptr;
  }
  return p;
}

template <class T>
void StepAssembler::put(std::optional<T>& field, const T& value) {
  if (field) {
    ++counts_.repeated;
    return;
  }
  field = value;
}

void StepAssembler::add_robot(SimTime t, const Pose2& X_WR) {
  if (Partial* p = slot(t)) put(p->robot, X_WR);
}

void StepAssembler::add_person(SimTime t, const Pose2& X_WH) {
  if (Partial* p = slot(t)) put(p->person, X_WH);
}

void StepAssembler::add_contact(SimTime t, Contact contact) {
  if (Partial* p = slot(t)) put(p->contact, contact);
}

std::optional<AssembledStep> StepAssembler::pop() {
  for (auto it = pending_.begin(); it != pending_.end(); ++it) {
    if (!it->second.complete()) continue;
    AssembledStep step{it->first, *it->second.robot, *it->second.person, *it->second.contact};
    counts_.incomplete_dropped += static_cast<std::uint64_t>(std::distance(pending_.begin(), it));
    pending_.erase(pending_.begin(), std::next(it));
    last_popped_ = step.time;
    return step;
  }
  return std::nullopt;
}

void StepAssembler::clear() {
  pending_.clear();
  last_popped_.reset();
}

}  // namespace follow::reward
