#include "follow_node/env_link.hpp"

#include <cstdio>
#include <stdexcept>

#include "follow_dds/names.hpp"
#include "follow_dds/topics.hpp"
#include "follow_node/convert.hpp"

namespace follow::node {

namespace {
using dds::QosPreset;
namespace control = follow_msgs::msg::EpisodeControl_Constants;
constexpr std::uint8_t kRunning = follow_msgs::msg::StepReward_Constants::RUNNING;
constexpr std::size_t kImage = 0, kReward = 1, kRobot = 2, kPerson = 3;  // the parts of a step

std::string in(const std::string& ns, const char* topic) { return dds::qualify_ros_name(ns, topic); }

bool is_of(const EpisodeRecord& r, std::uint32_t episode, std::uint32_t attempt) {
  return r.episode == episode && r.attempt == attempt;
}

using episode::fnv1a;
using episode::kFnvOffset;
}  // namespace

EnvLink::EnvLink(dds::Participant& p, std::string ros_namespace, EnvLinkOptions options)
    : namespace_(ros_namespace.empty() ? p.ros_namespace() : std::move(ros_namespace)),
      options_(std::move(options)),
      image_(p.make_reader<sensor_msgs::msg::ImagePubSubType>(in(namespace_, topics::kCameraImage),
                                                              QosPreset::kDefault, 4)),
      reward_(p.make_reader<follow_msgs::msg::StepRewardPubSubType>(in(namespace_, topics::kStepReward),
                                                                    QosPreset::kDefault, 16)),
      control_(p.make_reader<follow_msgs::msg::EpisodeControlPubSubType>(in(namespace_, topics::kEpisodeControl),
                                                                         QosPreset::kDefault)),
      cmd_(p.make_writer<geometry_msgs::msg::TwistPubSubType>(in(namespace_, topics::kCmdVel), QosPreset::kDefault)),
      status_(p, options_.node_name, namespace_),
      pending_(64, {true, true, options_.ground_truth, options_.ground_truth}) {
  if (options_.ground_truth) {
    odom_.emplace(p.make_reader<nav_msgs::msg::OdometryPubSubType>(in(namespace_, topics::kOdom),
                                                                   QosPreset::kDefault, 16));
    person_.emplace(p.make_reader<geometry_msgs::msg::PoseStampedPubSubType>(in(namespace_, topics::kPersonPose),
                                                                            QosPreset::kDefault, 16));
  }
}

void EnvLink::add_to(dds::Waiter& waiter) {
  waiter.add(image_);
  waiter.add(reward_);
  waiter.add(control_);
  if (odom_) waiter.add(*odom_);
  if (person_) waiter.add(*person_);
}

bool EnvLink::connected() const {
  bool ok = image_.matched() > 0 && reward_.matched() > 0 && control_.matched() > 0 && cmd_.matched() > 0;
  if (odom_) ok = ok && odom_->matched() > 0 && person_->matched() > 0;
  return ok;
}

std::vector<PolicyStep> EnvLink::poll() {
  follow_msgs::msg::EpisodeControl c;
  while (control_.take(c)) {
    if (c.command() != control::RESET) continue;
    if (!gate_.accept({c.episode(), c.attempt()})) continue;  // a repeat
    // The episode so far may not have ended here yet: its last step can still come.
    if (record_.steps > 0) {
      ending_ = record_;
      ending_scenario_ = scenario_;
    }
    record_ = EpisodeRecord{c.episode(), c.attempt(), c.seed(), 0, kFnvOffset, {}};
    scenario_ = c.scenario();
  }
  sensor_msgs::msg::Image img;
  while (image_.take(img)) {
    const std::size_t want = static_cast<std::size_t>(img.step()) * img.height();
    if (img.encoding() != "rgb8" || img.step() != img.width() * 3 || img.data().size() != want) {
      ++rejected_;
      continue;
    }
    const std::int64_t t = to_ns(img.header().stamp());
    pending_.add<kImage>(t, std::move(img));
  }
  follow_msgs::msg::StepReward r;
  while (reward_.take(r)) {
    const bool current = gate_.is_current({r.episode(), r.attempt()});
    const bool last_of_previous = ending_ && is_of(*ending_, r.episode(), r.attempt()) && r.status() != kRunning;
    if (!current && !last_of_previous) continue;  // another episode's
    pending_.add<kReward>(to_ns(r.header().stamp()), r);
  }
  if (odom_) {
    nav_msgs::msg::Odometry o;
    while (odom_->take(o))
      pending_.add<kRobot>(to_ns(o.header().stamp()), pose2_of(o.pose().pose()));
    geometry_msgs::msg::PoseStamped p;
    while (person_->take(p))
      pending_.add<kPerson>(to_ns(p.header().stamp()), pose2_of(p.pose()));
  }
  std::vector<PolicyStep> out;
  while (auto complete = pending_.pop()) {  // older partial steps are stale: dropped
    auto& image = std::get<kImage>(complete->parts);
    const auto& reward = *std::get<kReward>(complete->parts);
    const bool previous = !gate_.is_current({reward.episode(), reward.attempt()});
    if (previous && !(ending_ && is_of(*ending_, reward.episode(), reward.attempt())))
      continue;  // an episode older than the one before: nobody waits for it
    EpisodeRecord& rec = previous ? *ending_ : record_;
    PolicyStep step;
    step.time_ns = complete->time;
    step.episode = rec.episode;
    step.attempt = rec.attempt;
    step.seed = rec.seed;
    step.scenario = previous ? ending_scenario_ : scenario_;
    step.step = reward.step();
    step.reward = reward.reward();
    step.status = reward.status();
    step.cause = reward.cause();
    step.running = reward.status() == kRunning;
    step.image = episode::Frame{image->width(), image->height(), std::move(image->data())};
    step.robot = std::get<kRobot>(complete->parts);
    step.person = std::get<kPerson>(complete->parts);
    ++rec.steps;
    fnv1a(rec.observation_hash, step.image.rgb.data(), step.image.rgb.size());
    fnv1a(rec.observation_hash, &step.reward, sizeof step.reward);
    if (!step.running) step.finished = rec;
    if (previous) ending_.reset();
    out.push_back(std::move(step));
  }
  return out;
}

void EnvLink::act(double linear, double angular, int action) {
  record_.actions += static_cast<char>('0' + (action >= 0 && action <= 9 ? action : 9));
  geometry_msgs::msg::Twist tw;
  tw.linear().x(linear);
  tw.angular().z(angular);
  cmd_.write(tw);
}

Progress EnvLink::progress() const {
  return {record_.episode, record_.attempt, static_cast<std::uint32_t>(record_.actions.size()), gate_.handled(), rejected_,
          connected()};
}

void EnvLink::report(const std::string& message) { status_.report(NodeState::kRunning, progress(), message); }

void EnvLink::report_stopping() { status_.report(NodeState::kStopping, progress(), "shutdown", true); }

}  // namespace follow::node
