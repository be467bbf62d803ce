// follow_deploy: the trained policy on a robot's ROS 2 topics, with no lockstep, no reward
// and no orchestrator. Frames come best effort (as ROS cameras publish them); each one
// is checked, cropped to the training camera's field of view and resized to the policy's
// 128x128. A policy step runs on the first fresh frame once a control period has passed;
// its command goes out at once, and between steps the command is held or ramped at the
// publish rate. The safety layer (safety.hpp) has the last word on every command.
#include "deploy_node.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <set>
#include <thread>

#include "follow_dds/topics.hpp"
#include "follow_dds/waiter.hpp"
#include "follow_deploy/policy_runner.hpp"
#include "follow_episode/actions.hpp"
#include "follow_episode/reset_gate.hpp"
#include "follow_msgs/msg/DeployStatusPubSubTypes.h"
#include "follow_msgs/msg/EpisodeControlPubSubTypes.h"
#include "follow_node/convert.hpp"
#include "follow_node/shutdown.hpp"
#include "follow_node/status.hpp"
#include "follow_policies/vision.hpp"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "geometry_msgs/msg/TwistStampedPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "std_msgs/msg/BoolPubSubTypes.h"
#include "std_msgs/msg/EmptyPubSubTypes.h"

namespace follow::deploy {
namespace {

using dds::QosPreset;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace control = follow_msgs::msg::EpisodeControl_Constants;

// Nanoseconds of the wall clock (what header stamps of live sensors count).
std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

ImageView view_of(const sensor_msgs::msg::Image& m) {
  return {m.width(), m.height(), m.step(), m.encoding(), m.data().data(), m.data().size()};
}

class DeployNode {
 public:
  DeployNode(dds::Participant& p, const DeployOptions& o)
      : options_(o),
        policy_(o.policy, o.threads),
        adapter_([&] {
          InputOptions in = o.input;
          in.out_width = policy_.width();
          in.out_height = policy_.height();
          return in;
        }()),
        safety_(o.safety),
        image_(p.make_reader<sensor_msgs::msg::ImagePubSubType>(o.camera_topic, QosPreset::kSensorData)),
        estop_(p.make_reader<std_msgs::msg::BoolPubSubType>(o.estop_topic, QosPreset::kDefault)),
        reset_(p.make_reader<std_msgs::msg::EmptyPubSubType>(o.reset_topic, QosPreset::kDefault)),
        status_(p.make_writer<follow_msgs::msg::DeployStatusPubSubType>(o.status_topic, QosPreset::kDefault)) {
    if (o.stamped)
      cmd_stamped_.emplace(p.make_writer<geometry_msgs::msg::TwistStampedPubSubType>(o.cmd_topic, QosPreset::kDefault));
    else
      cmd_.emplace(p.make_writer<geometry_msgs::msg::TwistPubSubType>(o.cmd_topic, QosPreset::kDefault));
    if (o.detector) {
      policies::VisionOptions v;
      v.horizontal_fov = o.input.policy_hfov;  // it sees the policy's cropped view
      detector_ = std::make_unique<policies::VisionFollower>(v);
    }
    waiter_.add(image_);
    waiter_.add(estop_);
    waiter_.add(reset_);
    if (!o.harness.empty()) {
      control_.emplace(p.make_reader<follow_msgs::msg::EpisodeControlPubSubType>(
          o.harness + "/" + topics::kEpisodeControl, QosPreset::kDefault));
      waiter_.add(*control_);
      heartbeat_.emplace(p, "policy", o.harness);
    }
    start_ = std::chrono::steady_clock::now();
    publish_period_ = o.publish_rate > 0 ? 1.0 / o.publish_rate : 0.0;
    std::fprintf(stderr, "follow_deploy: %s; %s in, %s out (%s), every %.3g s, commands at %.3g Hz\n",
                 policy_.describe().c_str(), image_.topic().c_str(), o.cmd_topic.c_str(),
                 o.stamped ? "TwistStamped" : "Twist", o.safety.control_period, o.publish_rate);
  }

  int spin() {
    while (!node::shutdown_requested()) {
      double now = seconds();
      double wake = publish_period_ > 0 ? next_publish_ : now + 0.1;
      if (pending_) wake = std::min(wake, step_due(now) ? now : last_step_ + 0.9 * options_.safety.control_period);
      // The stale-frame stop is judged at every wake-up: wake when it falls due.
      if (const auto due = safety_.stale_at(); due && *due + 1e-3 > now) wake = std::min(wake, *due + 1e-3);
      if (wake > now) waiter_.wait(std::chrono::duration<double>(std::min(wake - now, 0.1)));
      now = seconds();
      drain(now);
      if (pending_ && step_due(now)) {
        step(now);
      } else {
        const Twist2 c = safety_.command(now);
        if (safety_.take_change() || (publish_period_ > 0 && now >= next_publish_)) publish(c, now);
      }
      report(now);
    }
    // Zero, several times over a reliable writer, before the process goes.
    safety_.shutdown();
    for (int i = 0; i < 3; ++i) {
      publish(safety_.command(seconds()), seconds());
      std::this_thread::sleep_for(20ms);
    }
    if (cmd_) cmd_->wait_for_acknowledgments(std::chrono::duration<double>(0.5));
    if (cmd_stamped_) cmd_stamped_->wait_for_acknowledgments(std::chrono::duration<double>(0.5));
    report(seconds(), true);
    return 0;
  }

 private:
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  bool step_due(double now) const { return !stepped_ || now - last_step_ >= 0.9 * options_.safety.control_period; }

  void drain(double now) {
    std_msgs::msg::Bool b;
    while (estop_.take(b)) {
      if (b.data() != safety_.estopped())
        std::fprintf(stderr, "follow_deploy: e-stop %s on %s\n", b.data() ? "pressed" : "released", estop_.topic().c_str());
      safety_.estop(b.data());
    }
    std_msgs::msg::Empty e;
    while (reset_.take(e)) reset_policy("a reset on " + reset_.topic());
    if (control_) {
      follow_msgs::msg::EpisodeControl c;
      while (control_->take(c)) {
        if (c.command() != control::RESET || !gate_.accept({c.episode(), c.attempt()})) continue;
        episode_ = c.episode();
        attempt_ = c.attempt();
        episode_steps_ = 0;
        reset_policy("");
      }
    }
    sensor_msgs::msg::Image img;
    while (image_.take(img)) {
      ++frames_;
      if (auto why = check_image(view_of(img)); !why.empty()) {
        reject(why);
        continue;
      }
      const std::int64_t stamp = node::to_ns(img.header().stamp());
      const std::int64_t wall = wall_ns();
      if (!safety_.frame(now, stamp, static_cast<double>(wall - stamp) * 1e-9)) continue;  // not fresh
      frame_taken_ = Clock::now();
      std::swap(latest_, img);
      pending_ = true;
    }
  }

  void reset_policy(const std::string& why) {
    policy_.reset();
    safety_.reset();
    if (detector_) detector_->reset();
    stepped_ = false;
    pending_ = false;
    if (!why.empty()) std::fprintf(stderr, "follow_deploy: policy state reset (%s)\n", why.c_str());
  }

  void reject(const std::string& why) {
    ++rejected_;
    // Each reason once in the log (the status counts them all).
    if (logged_rejections_.size() < 32 && logged_rejections_.insert(why).second)
      std::fprintf(stderr, "follow_deploy: rejected a frame on %s: %s (each reason logged once)\n",
                   image_.topic().c_str(), why.c_str());
    last_rejection_ = why;
  }

  // One policy step on the latest fresh frame: its command goes out before anything else.
  void step(double now) {
    pending_ = false;
    if (auto why = adapter_.convert(view_of(latest_), frame_); !why.empty()) {
      reject(why);
      return;
    }
    const int a = policy_.act(frame_);
    last_action_ = a;
    ++steps_;
    ++episode_steps_;
    stepped_ = true;
    last_step_ = now;
    const auto& act = episode::kPaperActions[a];
    safety_.policy(now, {act.linear, act.angular});
    publish(safety_.command(now), now);
    step_ms_ = std::chrono::duration<double, std::milli>(Clock::now() - frame_taken_).count();
    safety_.take_change();
    // The person estimate for the next steps, off the path from frame to command.
    if (detector_) {
      const auto d = detector_->detect(frame_.rgb.data(), static_cast<int>(frame_.width), static_cast<int>(frame_.height));
      safety_.person(d.has_value(), d ? d->bearing : 0.0);
    }
  }

  void publish(Twist2 t, double now) {
    last_cmd_ = t;
    if (publish_period_ > 0) next_publish_ = now + publish_period_;
    if (cmd_) {
      geometry_msgs::msg::Twist m;
      m.linear().x(t.linear);
      m.angular().z(t.angular);
      cmd_->write(m);
    } else {
      geometry_msgs::msg::TwistStamped m;
      const std::int64_t wall = wall_ns();
      m.header().stamp(node::to_time(wall));
      m.header().frame_id(options_.cmd_frame);
      m.twist().linear().x(t.linear);
      m.twist().angular().z(t.angular);
      cmd_stamped_->write(m);
    }
    if (safety_.state() != logged_state_ || safety_.reason() != logged_reason_) {
      std::fprintf(stderr, "follow_deploy: %s -> %s (%s) at %.2f s\n", to_string(logged_state_), to_string(safety_.state()),
                   safety_.reason().c_str(), now);
      logged_state_ = safety_.state();
      logged_reason_ = safety_.reason();
      publish_status(now);
    }
  }

  void publish_status(double now) {
    follow_msgs::msg::DeployStatus s;
    const std::int64_t wall = wall_ns();
    s.header().stamp(node::to_time(wall));
    s.state(static_cast<std::uint8_t>(safety_.state()));
    s.state_name(to_string(safety_.state()));
    s.reason(safety_.reason());
    s.frames_received(frames_);
    s.frames_rejected(rejected_);
    s.last_rejection(last_rejection_);
    s.policy_steps(steps_);
    s.last_action(static_cast<std::int8_t>(last_action_));
    s.unseen_steps(static_cast<std::uint32_t>(safety_.unseen_steps()));
    s.step_ms(step_ms_);
    s.linear(last_cmd_.linear);
    s.angular(last_cmd_.angular);
    status_.write(s);
    last_status_ = now;
  }

  void report(double now, bool force = false) {
    if (force || now - last_status_ >= 1.0) publish_status(now);
    if (heartbeat_) {
      const bool connected = image_.matched() > 0 && control_->matched() > 0;
      const node::Progress p{episode_, attempt_, episode_steps_, gate_.handled(), rejected_, connected};
      heartbeat_->report(force ? node::NodeState::kStopping : node::NodeState::kRunning, p,
                         force ? "shutdown" : last_rejection_, force);
    }
  }

  DeployOptions options_;
  PolicyRunner policy_;
  FrameAdapter adapter_;
  SafetyLayer safety_;
  std::unique_ptr<policies::VisionFollower> detector_;
  dds::Reader<sensor_msgs::msg::ImagePubSubType> image_;
  dds::Reader<std_msgs::msg::BoolPubSubType> estop_;
  dds::Reader<std_msgs::msg::EmptyPubSubType> reset_;
  dds::Writer<follow_msgs::msg::DeployStatusPubSubType> status_;
  std::optional<dds::Writer<geometry_msgs::msg::TwistPubSubType>> cmd_;
  std::optional<dds::Writer<geometry_msgs::msg::TwistStampedPubSubType>> cmd_stamped_;
  std::optional<dds::Reader<follow_msgs::msg::EpisodeControlPubSubType>> control_;
  std::optional<node::StatusReporter> heartbeat_;
  dds::Waiter waiter_;
  episode::ResetGate gate_;
  std::chrono::steady_clock::time_point start_;
  sensor_msgs::msg::Image latest_;
  episode::Frame frame_;
  bool pending_ = false;
  Clock::time_point frame_taken_{};
  double step_ms_ = 0.0;
  double publish_period_ = 0.0;
  double next_publish_ = 0.0;
  bool stepped_ = false;
  double last_step_ = 0.0;
  double last_status_ = -1e9;
  int last_action_ = -1;
  Twist2 last_cmd_;
  SafetyState logged_state_ = SafetyState::kWaiting;
  std::string logged_reason_ = "no frame yet";
  std::string last_rejection_;
  std::set<std::string> logged_rejections_;
  std::uint64_t frames_ = 0, rejected_ = 0, steps_ = 0;
  std::uint32_t episode_ = 0, attempt_ = 0, episode_steps_ = 0;
};

}  // namespace

int run_deploy(dds::Participant& participant, const DeployOptions& options) {
  DeployNode node(participant, options);
  return node.spin();
}

}  // namespace follow::deploy
