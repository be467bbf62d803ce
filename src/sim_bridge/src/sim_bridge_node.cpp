// sim_bridge: the simulator node of one environment instance. In lockstep (the default)
// RESET prepares an episode and START publishes its initial observation; then
// each velocity command advances exactly one control period: clock(t), the person's pose
// at t from actor_driver, the physics step with the person there, the frame rendered
// after it; then image, odometry, TF and contacts, all stamped t. In real time it steps
// on its own at the control period divided by the real-time factor, holding the last
// command.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <thread>
#include <utility>

#include "sim_bridge_node.hpp"

#include "follow_dds/participant.hpp"
#include "follow_episode/reset_gate.hpp"
#include "follow_episode/stamp_pairer.hpp"
#include "follow_dds/topics.hpp"
#include "follow_dds/waiter.hpp"
#include "follow_msgs/msg/ContactsPubSubTypes.h"
#include "follow_msgs/msg/EpisodeControlPubSubTypes.h"
#include "follow_msgs/msg/PersonGaitPubSubTypes.h"
#include "follow_node/convert.hpp"
#include "follow_node/shutdown.hpp"
#include "follow_node/status.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "rosgraph_msgs/msg/ClockPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "sim_bridge/episode_sim.hpp"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"

namespace follow::sim {
namespace {

using dds::QosPreset;
using namespace std::chrono_literals;
namespace control = follow_msgs::msg::EpisodeControl_Constants;


// With `lossless_frames`, the frames a reader may have left to acknowledge before the
// step waits for it (a frame is 49 KB).
constexpr int kLosslessFramesInFlight = 32;

// The camera's writer: reliable, keep last 4; with `lossless_frames`, every frame kept
// until each reliable reader has acknowledged it, kLosslessFramesInFlight at most.
eprosima::fastdds::dds::DataWriterQos image_qos(const NodeOptions& options) {
  auto qos = dds::writer_qos(QosPreset::kDefault, 4);
  if (options.lossless_frames) dds::keep_all(qos, kLosslessFramesInFlight, 0.2);
  return qos;
}

class SimBridgeNode {
 public:
  SimBridgeNode(dds::Participant& p, EpisodeSim& env, scenario::ScenarioPool& pool, const RenderOptions& render,
                const NodeOptions& options)
      : render_options_(render),
        env_(env),
        pool_(pool),
        options_(options),
        cmd_(p.make_reader<geometry_msgs::msg::TwistPubSubType>(topics::kCmdVel, QosPreset::kDefault)),
        person_(p.make_reader<geometry_msgs::msg::PoseStampedPubSubType>(topics::kPersonPose, QosPreset::kDefault, 16)),
        gait_(p.make_reader<follow_msgs::msg::PersonGaitPubSubType>(topics::kPersonGait, QosPreset::kDefault, 16)),
        control_(p.make_reader<follow_msgs::msg::EpisodeControlPubSubType>(topics::kEpisodeControl, QosPreset::kDefault)),
        image_(p.make_writer<sensor_msgs::msg::ImagePubSubType>(topics::kCameraImage, image_qos(options), "default")),
        odom_(p.make_writer<nav_msgs::msg::OdometryPubSubType>(topics::kOdom, QosPreset::kDefault, 16)),
        clock_(p.make_writer<rosgraph_msgs::msg::ClockPubSubType>(topics::kClock, QosPreset::kDefault, 16)),
        tf_(p.make_writer<tf2_msgs::msg::TFMessagePubSubType>(topics::kTf, QosPreset::kDefault, 16)),
        contacts_(p.make_writer<follow_msgs::msg::ContactsPubSubType>(topics::kContacts, QosPreset::kDefault, 16)),
        global_clock_(options.global_clock ? std::make_optional(p.make_writer<rosgraph_msgs::msg::ClockPubSubType>(
                                                 std::string("/") + topics::kClock, QosPreset::kDefault, 1))
                                           : std::nullopt),
        status_(p, "sim_bridge") {
    waiter_.add(cmd_);
    waiter_.add(control_);
    person_waiter_.add(person_);
    person_waiter_.add(gait_);
    const auto& cam = env_.robot().camera;
    image_msg_.header().frame_id(cam.frame);
    image_msg_.encoding(options_.bgr ? "bgr8" : "rgb8");
    image_msg_.is_bigendian(0);
  }

  int spin() {
    if (options_.realtime_factor > 0) return spin_realtime();
    while (!node::shutdown_requested()) {
      waiter_.wait(100ms);
      drain_control();
      geometry_msgs::msg::Twist cmd;
      while (cmd_.take(cmd)) on_command(cmd);
      report();
    }
    // The last frames reach every reader (a bag recorder stops after us) before we go.
    if (options_.lossless_frames && !image_.wait_for_acknowledgments(5s))
      std::fprintf(stderr, "sim_bridge: a reader of %s did not acknowledge the last frames within 5 s\n",
                   image_.topic().c_str());
    status_.report(node::NodeState::kStopping, progress(), "shutdown", true);
    return 0;
  }

 private:
  node::Progress progress() const {
    const bool connected = cmd_.matched() > 0 && person_.matched() > 0 && gait_.matched() > 0 && control_.matched() > 0;
    return {episode_, attempt_, steps_, gate_.handled(), rejected_, connected};
  }
  std::int64_t period_ns() const {
    return static_cast<std::int64_t>(std::llround(env_.control_period() * 1e9));
  }

  int spin_realtime() {
    // Nobody starts the episode here: wait until actor_driver hears the clock.
    while (!node::shutdown_requested() && (clock_.matched() < 1 || person_.matched() < 1)) {
      problem_ = "waiting for actor_driver on " + clock_.topic();
      report();
      std::this_thread::sleep_for(20ms);
    }
    problem_.clear();
    // Nobody may ever start an episode (a demo with ROS 2 tools alone): play the
    // scenario's first one at once. It does not count as a RESET handled, so an
    // orchestrator's RESET of episode 0 is not taken for a repeat.
    prepare_episode(env_.scenario().seed, 0);
    start_episode();
    auto next = std::chrono::steady_clock::now();
    const auto period = std::chrono::duration<double>(env_.control_period() / options_.realtime_factor);
    geometry_msgs::msg::Twist held;
    while (!node::shutdown_requested()) {
      geometry_msgs::msg::Twist cmd;
      while (cmd_.take(cmd)) {
        if (valid(cmd)) held = cmd;
      }
      drain_control();
      if (!advance(held.linear().x(), held.angular().z())) break;
      report();
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);  // pacing is the loop's, not the simulation's
    }
    status_.report(node::NodeState::kStopping, progress(), "shutdown", true);
    return 0;
  }

  void report() {
    status_.report(episode_active_ ? node::NodeState::kRunning : node::NodeState::kReady, progress(), problem_);
  }

  void reject(const std::string& why) {
    ++rejected_;
    if (why != problem_) std::fprintf(stderr, "sim_bridge: rejected %s\n", why.c_str());
    problem_ = why;
  }

  bool valid(const geometry_msgs::msg::Twist& t) {
    for (double v : {t.linear().x(), t.linear().y(), t.linear().z(), t.angular().x(), t.angular().y(), t.angular().z()})
      if (!std::isfinite(v)) {
        reject("a velocity command with a non-finite value on " + cmd_.topic());
        return false;
      }
    return true;
  }

  // Episode control said while a step waited for the person, then what came since.
  void drain_control() {
    std::vector<follow_msgs::msg::EpisodeControl> deferred;
    deferred.swap(deferred_);
    for (const auto& c : deferred) on_control(c);
    follow_msgs::msg::EpisodeControl c;
    while (control_.take(c)) on_control(c);
  }

  void on_control(const follow_msgs::msg::EpisodeControl& c) {
    if (c.command() == control::RESET) {
      if (!switch_scenario(c.scenario())) return;  // not handled: it is said again, and the problem reported
      if (!gate_.accept({c.episode(), c.attempt()})) return;  // a repeat
      attempt_ = c.attempt();
      prepare_episode(c.seed(), c.episode());
      if (options_.realtime_factor > 0) start_episode();  // nobody steps it: it runs at once
    } else if (c.command() == control::START) {
      if (options_.realtime_factor > 0) return;  // it started on RESET: the clock runs on its own
      if (!prepared_) reject("START without a RESET before it");
      else start_episode();
    } else if (c.command() == control::STOP) {
      episode_active_ = false;
      prepared_ = false;
    } else {
      reject("episode control with unknown command " + std::to_string(c.command()));
    }
  }

  // The episode's scenario, named by its RESET ("" or the one playing: no change).
  bool switch_scenario(const std::string& name) {
    if (name.empty() || name == env_.scenario().name) return true;
    try {
      env_.set_scenario(pool_.get(name));
      std::fprintf(stderr, "sim_bridge: plays scenario %s from now on\n", name.c_str());
      return true;
    } catch (const std::exception& e) {
      reject(std::string("a RESET: ") + e.what());
      return false;
    }
  }

  void on_command(const geometry_msgs::msg::Twist& cmd) {
    if (!episode_active_) {
      reject("a velocity command outside an episode (send RESET, then START)");
      return;
    }
    if (!valid(cmd)) return;
    advance(cmd.linear().x(), cmd.angular().z());
  }

  void prepare_episode(std::uint64_t seed, std::uint32_t episode) {
    episode_ = episode;
    steps_ = 0;
    episode_active_ = false;
    env_.reset(seed, episode);
    prepared_ = true;
  }

  void start_episode() {
    prepared_ = false;
    episode_active_ = true;
    // The clock runs on across episodes: a new episode starts one period after the last
    // step, so a late message of the last episode can never pair with one of this.
    const std::int64_t t0 = started_once_ ? now_ns_ + period_ns() : options_.clock_start_ns;
    started_once_ = true;
    publish_clock(t0);
    const auto person = wait_person(t0);
    if (!person) return;
    publish_observation(t0);
  }

  // One control period; false when shutting down.
  bool advance(double linear, double angular) {
    const std::int64_t t = now_ns_ + period_ns();
    publish_clock(t);
    const auto person = wait_person(t);
    if (!person) return !node::shutdown_requested();  // shut down, or the step abandoned
    env_.step(linear, angular, *person);
    ++steps_;
    publish_observation(t);
    return true;
  }

  void publish_clock(std::int64_t t) {
    now_ns_ = t;
    rosgraph_msgs::msg::Clock c;
    c.clock(node::to_time(t));
    clock_.write(c);
    if (global_clock_) global_clock_->write(c);
  }

  // The person's pose and gait stamped exactly t, paired by stamp (two topics, so they
  // come in either order); older ones are dropped. Episode control said meanwhile is
  // kept for drain_control(), and a STOP or a new RESET abandons the step (nullopt).
  std::optional<actor::PersonState> wait_person(std::int64_t t) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.person_timeout);
    auto resend = std::chrono::steady_clock::now() + 1s;
    while (!node::shutdown_requested()) {
      geometry_msgs::msg::PoseStamped p;
      while (person_.take(p)) {
        if (!node::is_valid(p.pose())) {
          reject("a person pose with a non-finite value on " + person_.topic());
          continue;
        }
        actor::PersonState st;
        st.X_WH.translation() = Eigen::Vector3d(p.pose().position().x(), p.pose().position().y(), 0.0);
        st.X_WH.linear() =
            Eigen::AngleAxisd(node::yaw_of(p.pose().orientation()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
        person_parts_.add<0>(node::to_ns(p.header().stamp()), st);
      }
      follow_msgs::msg::PersonGait g;
      while (gait_.take(g)) {
        if (!std::isfinite(g.phase()) || !std::isfinite(g.distance()) || !std::isfinite(g.speed())) {
          reject("a person gait with a non-finite value on " + gait_.topic());
          continue;
        }
        person_parts_.add<1>(node::to_ns(g.header().stamp()), g);
      }
      while (auto both = person_parts_.pop()) {
        if (both->time != t) continue;  // another step's: never paired with this one
        actor::PersonState pose = *std::get<0>(both->parts);
        const auto& gait = *std::get<1>(both->parts);
        pose.walk_phase = gait.phase();
        pose.walking = gait.walking();
        pose.distance = gait.distance();
        pose.speed = gait.speed();
        return pose;
      }
      follow_msgs::msg::EpisodeControl c;
      bool abandon = false;
      while (control_.take(c)) {
        deferred_.push_back(c);
        abandon = abandon || c.command() == control::STOP ||
                  (c.command() == control::RESET && !gate_.is_current({c.episode(), c.attempt()}));
      }
      if (abandon) return std::nullopt;
      if (std::chrono::steady_clock::now() > resend) {
        // A tick the actor never heard (it matched late): say it again; actor_driver
        // answers every tick, and a repeat of the same time changes nothing.
        publish_clock(t);
        resend = std::chrono::steady_clock::now() + 1s;
      }
      if (std::chrono::steady_clock::now() > deadline) {
        problem_ = "waiting for the person's pose and gait at t=" + std::to_string(static_cast<double>(t) * 1e-9) +
                   " s on " + person_.topic() + " (is actor_driver running?)";
        report();
      }
      person_waiter_.wait(100ms);
    }
    return std::nullopt;
  }

  void publish_observation(std::int64_t t) {
    const SimStep& s = env_.state();
    const auto stamp = node::to_time(t);
    env_.render(image_msg_.data());  // straight into the message: the writer's serialisation is the one copy
    if (options_.bgr) {
      auto& px = image_msg_.data();
      for (std::size_t i = 0; i + 2 < px.size(); i += 3) std::swap(px[i], px[i + 2]);
    }
    const auto& cam = env_.robot().camera;
    const RenderOptions& ro = render_options_;  // the size the renderer was made with
    image_msg_.header().stamp(stamp);
    image_msg_.height(static_cast<std::uint32_t>(ro.height));
    image_msg_.width(static_cast<std::uint32_t>(ro.width));
    image_msg_.step(static_cast<std::uint32_t>(ro.width * 3));
    // Lossless frames: a reader that far behind holds the step here until it catches up.
    bool waited = false;
    while (!image_.write(image_msg_) && options_.lossless_frames && !node::shutdown_requested()) {
      if (!waited)
        problem_ = "waiting for a reader of " + image_.topic() + " " + std::to_string(kLosslessFramesInFlight) +
                   " frames behind";
      waited = true;
      report();
    }
    if (waited) problem_.clear();

    nav_msgs::msg::Odometry o;
    o.header().stamp(stamp);
    o.header().frame_id("odom");
    o.child_frame_id("base_footprint");
    o.pose().pose().position().x(s.robot.x);
    o.pose().pose().position().y(s.robot.y);
    o.pose().pose().orientation() = node::from_yaw(s.robot.yaw);
    o.twist().twist().linear().x(s.linear);
    o.twist().twist().angular().z(s.angular);
    odom_.write(o);

    tf2_msgs::msg::TFMessage tf;
    auto transform = [&](const char* parent, const std::string& child, const Eigen::Isometry3d& X) {
      geometry_msgs::msg::TransformStamped ts;
      ts.header().stamp(stamp);
      ts.header().frame_id(parent);
      ts.child_frame_id(child);
      ts.transform().translation().x(X.translation().x());
      ts.transform().translation().y(X.translation().y());
      ts.transform().translation().z(X.translation().z());
      const Eigen::Quaterniond q(X.linear());
      ts.transform().rotation().x(q.x());
      ts.transform().rotation().y(q.y());
      ts.transform().rotation().z(q.z());
      ts.transform().rotation().w(q.w());
      tf.transforms().push_back(ts);
    };
    transform("world", "odom", Eigen::Isometry3d::Identity());
    transform("odom", "base_footprint", isometry(s.robot));
    transform("base_footprint", cam.frame, cam.X_BC);
    tf_.write(tf);

    follow_msgs::msg::Contacts contacts;
    contacts.header().stamp(stamp);
    contacts.header().frame_id("world");
    for (const auto& c : s.contacts) {
      follow_msgs::msg::Contact m;
      m.other(c.other);
      m.kind(static_cast<std::uint8_t>(c.kind));
      m.position().x(c.point.x());
      m.position().y(c.point.y());
      m.position().z(c.point.z());
      m.normal().x(c.normal.x());
      m.normal().y(c.normal.y());
      m.normal().z(c.normal.z());
      m.depth(c.depth);
      contacts.contacts().push_back(m);
    }
    contacts_.write(contacts);
  }

  RenderOptions render_options_;
  EpisodeSim& env_;
  scenario::ScenarioPool& pool_;
  NodeOptions options_;
  dds::Reader<geometry_msgs::msg::TwistPubSubType> cmd_;
  dds::Reader<geometry_msgs::msg::PoseStampedPubSubType> person_;
  dds::Reader<follow_msgs::msg::PersonGaitPubSubType> gait_;
  dds::Reader<follow_msgs::msg::EpisodeControlPubSubType> control_;
  dds::Writer<sensor_msgs::msg::ImagePubSubType> image_;
  dds::Writer<nav_msgs::msg::OdometryPubSubType> odom_;
  dds::Writer<rosgraph_msgs::msg::ClockPubSubType> clock_;
  dds::Writer<tf2_msgs::msg::TFMessagePubSubType> tf_;
  dds::Writer<follow_msgs::msg::ContactsPubSubType> contacts_;
  std::optional<dds::Writer<rosgraph_msgs::msg::ClockPubSubType>> global_clock_;  // /clock, with --global-clock
  node::StatusReporter status_;
  dds::Waiter waiter_;
  dds::Waiter person_waiter_;
  episode::StampPairer<actor::PersonState, follow_msgs::msg::PersonGait> person_parts_;
  std::vector<follow_msgs::msg::EpisodeControl> deferred_;  // said while a step waited for the person
  sensor_msgs::msg::Image image_msg_;
  std::int64_t now_ns_ = 0;
  std::uint32_t episode_ = 0;
  std::uint32_t steps_ = 0;
  std::uint64_t rejected_ = 0;
  episode::ResetGate gate_;
  std::uint32_t attempt_ = 0;
  bool prepared_ = false;
  bool started_once_ = false;
  bool episode_active_ = false;
  std::string problem_;
};

}  // namespace

int run_sim_bridge(dds::Participant& participant, EpisodeSim& env, scenario::ScenarioPool& pool,
                   const RenderOptions& render, const NodeOptions& options) {
  SimBridgeNode node(participant, env, pool, render, options);
  return node.spin();
}

}  // namespace follow::sim
