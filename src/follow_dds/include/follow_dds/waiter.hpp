#pragma once
// Blocks a node's own loop until one of its readers has data (or it is woken), so that
// all the node's work runs on its thread, never on a middleware callback.
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>

#include "follow_dds/participant.hpp"

namespace follow::dds {

class Waiter {
 public:
  Waiter();
  ~Waiter();
  Waiter(const Waiter&) = delete;
  Waiter& operator=(const Waiter&) = delete;

  template <class PubSubType>
  void add(Reader<PubSubType>& reader) {
    attach(reader.data_condition());
  }
  /// Waits until a reader has data, wake() was called, or `timeout` passed; true unless
  /// it timed out. Drain every reader after it returns: data-available resets on take.
  bool wait(Duration timeout);
  /// Makes the current or next wait() return (safe from a signal-handling thread).
  void wake();

 private:
  void attach(eprosima::fastdds::dds::Condition& condition);
  eprosima::fastdds::dds::WaitSet waitset_;
  eprosima::fastdds::dds::GuardCondition guard_;
};

}  // namespace follow::dds
