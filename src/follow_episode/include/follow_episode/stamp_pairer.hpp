#pragma once
// The one rule for putting a step together from parts that travel on different topics:
// parts pair by their exact stamp (simulation time, ns), never by arrival. A step is
// complete when every required part for exactly that time has come. Handing out a step
// drops the incomplete steps older than it (overtaken: they can no longer complete in
// order); a part older than the last step handed out, and a second part of one kind for
// one time, are counted, not used. DDS orders nothing across topics, so every node that
// reads more than one topic a step needs this.
#include <array>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <map>
#include <optional>
#include <tuple>
#include <utility>

namespace follow::episode {

/// Simulation time in nanoseconds.
using SimTime = std::int64_t;

struct PairerCounts {
  std::uint64_t incomplete_dropped = 0;  ///< steps overtaken before all their parts came
  std::uint64_t stale = 0;               ///< parts older than the last step handed out
  std::uint64_t repeated = 0;            ///< a part that came twice for one time
  std::uint64_t overflow = 0;            ///< oldest times dropped past max_pending
};

template <class... Parts>
class StampPairer {
 public:
  static constexpr std::size_t kParts = sizeof...(Parts);
  using Slot = std::tuple<std::optional<Parts>...>;
  struct Step {
    SimTime time = 0;
    Slot parts;  ///< every required part set; an optional one may be missing
  };

  /// `required[i]`: part i must come for a step to be complete (all, by default).
  explicit StampPairer(std::size_t max_pending = 64, std::array<bool, kParts> required = all())
      : max_pending_(max_pending), required_(required) {}

  /// Part I of the step at `t`.
  template <std::size_t I, class T>
  void add(SimTime t, T&& value) {
    Slot* s = slot(t);
    if (!s) return;
    auto& field = std::get<I>(*s);
    if (field) {
      ++counts_.repeated;
      return;
    }
    field = std::forward<T>(value);
  }

  /// The oldest complete step, if any; the incomplete ones older than it are dropped.
  std::optional<Step> pop() {
    for (auto it = pending_.begin(); it != pending_.end(); ++it) {
      if (!complete(it->second, std::index_sequence_for<Parts...>{})) continue;
      Step step{it->first, std::move(it->second)};
      counts_.incomplete_dropped += static_cast<std::uint64_t>(std::distance(pending_.begin(), it));
      pending_.erase(pending_.begin(), std::next(it));
      last_popped_ = step.time;
      return step;
    }
    return std::nullopt;
  }

  /// Forgets everything pending and the last step handed out (a new episode, or a new
  /// clock), keeping the counts.
  void clear() {
    pending_.clear();
    last_popped_.reset();
  }
  const PairerCounts& counts() const { return counts_; }
  std::size_t pending() const { return pending_.size(); }

 private:
  static constexpr std::array<bool, kParts> all() {
    std::array<bool, kParts> a{};
    for (auto& b : a) b = true;
    return a;
  }
  template <std::size_t... I>
  bool complete(const Slot& s, std::index_sequence<I...>) const {
    return ((!required_[I] || std::get<I>(s).has_value()) && ...);
  }
  Slot* slot(SimTime t) {
    if (last_popped_ && t <= *last_popped_) {
      ++counts_.stale;
      return nullptr;
    }
    Slot* s = &pending_[t];
    while (pending_.size() > max_pending_) {
      const bool evicting_new = pending_.begin()->first == t;
      pending_.erase(pending_.begin());
      ++counts_.overflow;
      if (evicting_new) return nullptr;
    }
    return s;
  }

  std::size_t max_pending_;
  std::array<bool, kParts> required_;
  std::map<SimTime, Slot> pending_;
  std::optional<SimTime> last_popped_;
  PairerCounts counts_;
};

}  // namespace follow::episode
