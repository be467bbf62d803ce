#include "reward_monitor_node.hpp"

#include <cmath>
#include <cstdio>

#include "follow_dds/topics.hpp"
#include "follow_node/convert.hpp"
#include "follow_node/shutdown.hpp"

namespace follow::reward {
namespace {

using dds::QosPreset;
using follow_msgs::msg::EpisodeControl;
namespace control = follow_msgs::msg::EpisodeControl_Constants;
namespace contact = follow_msgs::msg::Contact_Constants;

}  // namespace

RewardMonitorNode::RewardMonitorNode(dds::Participant& participant, const MonitorParams& params,
                                     const std::string& csv_path)
    : odom_(participant.make_reader<nav_msgs::msg::OdometryPubSubType>(topics::kOdom, QosPreset::kDefault, 64)),
      person_(participant.make_reader<geometry_msgs::msg::PoseStampedPubSubType>(topics::kPersonPose,
                                                                                QosPreset::kDefault, 64)),
      contacts_(participant.make_reader<follow_msgs::msg::ContactsPubSubType>(topics::kContacts,
                                                                             QosPreset::kDefault, 64)),
      control_(participant.make_reader<follow_msgs::msg::EpisodeControlPubSubType>(topics::kEpisodeControl,
                                                                                  QosPreset::kDefault)),
      reward_(participant.make_writer<follow_msgs::msg::StepRewardPubSubType>(topics::kStepReward,
                                                                             QosPreset::kDefault, 64)),
      metrics_(participant.make_writer<follow_msgs::msg::EpisodeMetricsPubSubType>(topics::kEpisodeMetrics,
                                                                                  QosPreset::kDefault, 64)),
      status_(participant, "reward_monitor"),
      monitor_(params) {
  if (!csv_path.empty()) {
    csv_ = std::make_unique<EpisodeCsv>(csv_path);
    if (csv_->repaired_bytes() > 0)
      std::fprintf(stderr, "reward_monitor: %s: removed an unfinished last line (%zu bytes) left by an interrupted run\n",
                   csv_path.c_str(), csv_->repaired_bytes());
  }
  waiter_.add(odom_);
  waiter_.add(person_);
  waiter_.add(contacts_);
  waiter_.add(control_);
}

void RewardMonitorNode::reject(const std::string& why) {
  ++rejected_;
  if (why != last_problem_) std::fprintf(stderr, "reward_monitor: rejected %s\n", why.c_str());
  last_problem_ = why;
}

void RewardMonitorNode::on_control(const EpisodeControl& c) {
  switch (c.command()) {
    case control::RESET:
      // A repeat of the RESET just handled (the sender says it again until every node has
      // it) must not throw away the episode's first parts.
      if (!gate_.accept({c.episode(), c.attempt()})) break;
      monitor_.reset({c.episode(), c.attempt(), c.seed(), c.scenario()});
      break;
    case control::START:
      break;  // judging begins with the initial state the simulator publishes on reset
    case control::STOP:
      monitor_.stop();
      break;
    default:
      reject("episode control with unknown command " + std::to_string(c.command()));
  }
}

void RewardMonitorNode::drain() {
  EpisodeControl c;
  while (control_.take(c)) on_control(c);

  nav_msgs::msg::Odometry odom;
  while (odom_.take(odom)) {
    if (!node::is_valid(odom.pose().pose())) {
      reject("odometry with a non-finite pose or non-unit quaternion on " + odom_.topic());
      continue;
    }
    monitor_.parts().add_robot(node::to_ns(odom.header().stamp()), node::pose2_of(odom.pose().pose()));
  }
  geometry_msgs::msg::PoseStamped person;
  while (person_.take(person)) {
    if (!node::is_valid(person.pose())) {
      reject("person pose with a non-finite pose or non-unit quaternion on " + person_.topic());
      continue;
    }
    monitor_.parts().add_person(node::to_ns(person.header().stamp()), node::pose2_of(person.pose()));
  }
  follow_msgs::msg::Contacts contacts;
  while (contacts_.take(contacts)) {
    Contact worst = Contact::kNone;
    bool valid = true;
    for (const auto& k : contacts.contacts()) {
      switch (k.kind()) {
        case contact::PERSON: worst = Contact::kPerson; break;
        case contact::OBSTACLE: if (worst != Contact::kPerson) worst = Contact::kObstacle; break;
        case contact::WALL: if (worst == Contact::kNone) worst = Contact::kWall; break;
        default: valid = false;
      }
    }
    if (!valid) {
      reject("contacts with an unknown contact kind on " + contacts_.topic());
      continue;
    }
    monitor_.parts().add_contact(node::to_ns(contacts.header().stamp()), worst);
  }
  for (const StepOutcome& o : monitor_.poll()) publish(o);
}

void RewardMonitorNode::publish(const StepOutcome& o) {
  const EpisodeId& id = monitor_.episode();
  follow_msgs::msg::StepReward r;
  r.header().stamp(node::to_time(o.time));
  r.header().frame_id("base_footprint");
  r.episode(id.episode);
  r.attempt(id.attempt);
  r.step(static_cast<std::uint32_t>(o.verdict.step));
  r.reward(o.terms.reward);
  r.constant_term(o.terms.constant_term);
  r.distance_term(o.terms.distance_term);
  r.angle_term(o.terms.angle_term);
  r.distance(o.terms.distance);
  r.bearing(o.terms.bearing);
  r.alpha(o.terms.alpha);
  r.person_in_view(o.verdict.person_in_view);
  r.lost_steps(static_cast<std::uint32_t>(o.verdict.lost_steps));
  r.status(static_cast<std::uint8_t>(o.verdict.status));
  r.cause(static_cast<std::uint8_t>(o.verdict.cause));
  reward_.write(r);
  if (!o.metrics) return;

  const EpisodeMetrics& m = *o.metrics;
  if (csv_) csv_->append(m);  // on disk before anyone hears the episode ended
  follow_msgs::msg::EpisodeMetrics out;
  out.header().stamp(node::to_time(o.time));
  out.episode(m.id.episode);
  out.attempt(m.id.attempt);
  out.seed(m.id.seed);
  out.scenario(m.id.scenario);
  out.accumulated_reward(m.accumulated_reward);
  out.length(static_cast<std::uint32_t>(m.length));
  out.failed(m.failed);
  out.cause(static_cast<std::uint8_t>(m.cause));
  out.mean_distance_error(m.mean_distance_error);
  out.in_view_fraction(m.in_view_fraction);
  out.in_band_fraction(m.in_band_fraction);
  out.closest_approach(m.closest_approach);
  out.steps_too_close(static_cast<std::uint32_t>(m.steps_too_close));
  out.reacquisitions(static_cast<std::uint32_t>(m.reacquisitions));
  out.mean_reacquire_steps(m.mean_reacquire_steps);
  out.max_reacquire_steps(static_cast<std::uint32_t>(m.max_reacquire_steps));
  metrics_.write(out);
}

int RewardMonitorNode::spin() {
  using namespace std::chrono_literals;
  while (!node::shutdown_requested()) {
    waiter_.wait(100ms);
    drain();
    const auto& counts = monitor_.parts().counts();
    const std::uint64_t unpaired = counts.incomplete_dropped + counts.stale + counts.repeated + counts.overflow;
    const auto state = monitor_.state() == MonitorState::kRunning ? node::NodeState::kRunning : node::NodeState::kReady;
    const bool connected = odom_.matched() > 0 && person_.matched() > 0 && contacts_.matched() > 0 && control_.matched() > 0;
    status_.report(state, {monitor_.episode().episode, monitor_.episode().attempt, static_cast<std::uint32_t>(monitor_.steps()), gate_.handled(),
                           rejected_ + unpaired, connected});
  }
  status_.report(node::NodeState::kStopping,
                 {monitor_.episode().episode, monitor_.episode().attempt, static_cast<std::uint32_t>(monitor_.steps()), gate_.handled(), rejected_},
                 "shutdown", true);
  return 0;
}

}  // namespace follow::reward
