#include "follow_dds/waiter.hpp"

namespace follow::dds {
namespace fdds = eprosima::fastdds::dds;

Waiter::Waiter() { waitset_.attach_condition(guard_); }

Waiter::~Waiter() { waitset_.detach_condition(guard_); }

void Waiter::attach(fdds::Condition& condition) { waitset_.attach_condition(condition); }

bool Waiter::wait(Duration timeout) {
  fdds::ConditionSeq active;
  const auto rc = waitset_.wait(active, eprosima::fastrtps::Duration_t(timeout.count()));
  guard_.set_trigger_value(false);
  return rc == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

void Waiter::wake() { guard_.set_trigger_value(true); }

}  // namespace follow::dds
