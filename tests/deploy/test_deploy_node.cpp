// follow_deploy as its own process over DDS, as a robot would run it: camera frames in,
// velocity commands out, with the safety layer's rules seen from outside: commands while
// frames come, zero once they stop, e-stop latched until released, bad frames refused and
// counted while the node goes on, every encoding taken, zero on SIGTERM; and a Cyclone
// DDS camera (a foreign vendor, as a ROS 2 camera driver on rmw_cyclonedds) driving it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <functional>
#include <thread>

#include "follow_dds/participant.hpp"
#include "follow_dds/process.hpp"
#include "follow_msgs/msg/DeployStatusPubSubTypes.h"
#include "follow_node/convert.hpp"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "geometry_msgs/msg/TwistStampedPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "std_msgs/msg/BoolPubSubTypes.h"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using follow::dds::QosPreset;

int test_domain(int offset) { return 1 + static_cast<int>((getpid() * 7 + offset) % 99); }

struct Command {
  Clock::time_point at;
  double linear, angular;
};

class DeployNodeTest : public ::testing::Test {
 protected:
  void start(int domain, const std::string& camera, std::vector<std::string> extra = {}, bool stamped = false) {
    follow::dds::ParticipantOptions o;
    o.name = "deploy_test";
    o.domain_id = domain;
    o.localhost_only = true;
    p_ = std::make_unique<follow::dds::Participant>(o);
    image_.emplace(p_->make_writer<sensor_msgs::msg::ImagePubSubType>(camera, QosPreset::kSensorData));
    estop_.emplace(p_->make_writer<std_msgs::msg::BoolPubSubType>("/t/estop", QosPreset::kDefault));
    if (stamped)
      stamped_.emplace(p_->make_reader<geometry_msgs::msg::TwistStampedPubSubType>("/t/cmd_vel", QosPreset::kDefault, 1000));
    else
      cmd_.emplace(p_->make_reader<geometry_msgs::msg::TwistPubSubType>("/t/cmd_vel", QosPreset::kDefault, 1000));
    status_.emplace(p_->make_reader<follow_msgs::msg::DeployStatusPubSubType>("/t/status", QosPreset::kDefault, 100));
    std::vector<std::string> argv = {FOLLOW_DEPLOY, "--domain", std::to_string(domain), "--camera-topic", camera,
                                     "--cmd-topic", "/t/cmd_vel", "--estop-topic", "/t/estop", "--status-topic",
                                     "/t/status", "--reset-topic", "/t/reset", "--control-period", "0.2",
                                     "--publish-rate", "20", "--no-detector"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    follow::proc::SpawnOptions so;
    so.env = {"ROS_LOCALHOST_ONLY=1"};
    node_.emplace(argv, so);
    if (stamped) stamped_->wait_for_matched(1, 60s);
    else cmd_->wait_for_matched(1, 60s);
    status_->wait_for_matched(1, 60s);
    estop_->wait_for_matched(1, 60s);
  }
  void wait_camera_matched() { image_->wait_for_matched(1, 60s); }

  sensor_msgs::msg::Image frame(std::uint32_t w, std::uint32_t h, const std::string& enc, int ch) {
    sensor_msgs::msg::Image m;
    m.width(w);
    m.height(h);
    m.encoding(enc);
    m.step(w * static_cast<std::uint32_t>(ch));
    m.data().resize(static_cast<std::size_t>(m.step()) * h);
    for (std::size_t i = 0; i < m.data().size(); ++i) m.data()[i] = static_cast<std::uint8_t>((i * 13) >> 4);
    return m;
  }
  void send(sensor_msgs::msg::Image m) {
    m.header().stamp(follow::node::to_time(++stamp_ * 100000000LL));
    image_->write(m);
  }
  // Good frames every 0.1 s for `seconds`, with `between` called before each.
  void stream(double seconds, const std::function<void(int)>& between = {}) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    for (int i = 0; Clock::now() < end; ++i) {
      if (between) between(i);
      send(frame(320, 240, "bgr8", 3));
      collect(100ms);
    }
  }
  void collect(std::chrono::milliseconds for_) {
    const auto end = Clock::now() + for_;
    do {
      geometry_msgs::msg::Twist t;
      while (cmd_ && cmd_->take(t)) cmds_.push_back({Clock::now(), t.linear().x(), t.angular().z()});
      geometry_msgs::msg::TwistStamped ts;
      while (stamped_ && stamped_->take(ts)) {
        cmds_.push_back({Clock::now(), ts.twist().linear().x(), ts.twist().angular().z()});
        last_stamped_ = ts;
      }
      follow_msgs::msg::DeployStatus s;
      while (status_->take(s)) last_status_ = s;
      std::this_thread::sleep_for(5ms);
    } while (Clock::now() < end);
  }
  bool moving_since(Clock::time_point t) const {
    for (const auto& c : cmds_)
      if (c.at >= t && (c.linear != 0 || c.angular != 0)) return true;
    return false;
  }

  std::unique_ptr<follow::dds::Participant> p_;
  std::optional<follow::dds::Writer<sensor_msgs::msg::ImagePubSubType>> image_;
  std::optional<follow::dds::Writer<std_msgs::msg::BoolPubSubType>> estop_;
  std::optional<follow::dds::Reader<geometry_msgs::msg::TwistPubSubType>> cmd_;
  std::optional<follow::dds::Reader<geometry_msgs::msg::TwistStampedPubSubType>> stamped_;
  geometry_msgs::msg::TwistStamped last_stamped_;
  std::optional<follow::dds::Reader<follow_msgs::msg::DeployStatusPubSubType>> status_;
  std::optional<follow::proc::Child> node_;
  std::vector<Command> cmds_;
  follow_msgs::msg::DeployStatus last_status_;
  std::int64_t stamp_ = 0;
};

TEST_F(DeployNodeTest, FollowsOnFramesStopsWhenTheyStopAndOnEStopRefusesBadFramesAndStopsOnSigterm) {
  start(test_domain(0), "/t/camera");
  wait_camera_matched();
  // Nothing before a frame: zero.
  collect(300ms);
  for (const auto& c : cmds_) EXPECT_TRUE(c.linear == 0 && c.angular == 0);
  const auto t0 = Clock::now();
  stream(2.0);
  EXPECT_TRUE(moving_since(t0)) << "no non-zero command while frames came";
  EXPECT_EQ(last_status_.state_name(), "following");
  EXPECT_GT(last_status_.policy_steps(), 5u);

  // Bad frames among good ones: each refused and counted; the node follows on.
  const auto t_bad = Clock::now();
  stream(1.5, [&](int i) {
    auto bad = frame(320, 240, "bgr8", 3);
    if (i % 3 == 0) bad.step(100);
    if (i % 3 == 1) bad.encoding("yuv422");
    if (i % 3 == 2) bad.data().resize(10);
    send(bad);
  });
  stream(1.2);  // good frames only, for a status a second to report the count
  EXPECT_GE(last_status_.frames_rejected(), 12u);
  EXPECT_NE(last_status_.last_rejection(), "");
  EXPECT_EQ(last_status_.state_name(), "following");
  EXPECT_TRUE(moving_since(t_bad));
  EXPECT_FALSE(node_->poll()) << "follow_deploy died on bad frames";

  // Every encoding at an odd size is taken.
  const auto rejected = last_status_.frames_rejected();
  for (int i = 0; i < 4; ++i) {
    send(frame(333, 251, "mono8", 1));
    send(frame(333, 251, "rgba8", 4));
    send(frame(101, 77, "bgra8", 4));
    send(frame(641, 479, "rgb8", 3));
    collect(100ms);
  }
  stream(1.2);  // a status a second
  EXPECT_EQ(last_status_.frames_rejected(), rejected) << last_status_.last_rejection();

  // Frames stop: zero within the timeout (two periods: 0.4 s), then zero for good.
  stream(1.0);
  const auto last_frame = Clock::now();
  cmds_.clear();
  collect(1500ms);
  Clock::time_point first_zero{};
  for (const auto& c : cmds_)
    if (c.linear == 0 && c.angular == 0) {
      first_zero = c.at;
      break;
    }
  ASSERT_NE(first_zero, Clock::time_point{}) << "no zero command after the frames stopped";
  const double after = std::chrono::duration<double>(first_zero - last_frame).count();
  EXPECT_LE(after, 0.4 + 0.35) << "zero came " << after << " s after the last frame";
  EXPECT_FALSE(moving_since(first_zero));
  EXPECT_EQ(last_status_.reason(), "frames stale");

  // Frames again: it moves; an e-stop stops it at once and until released.
  stream(1.5);
  ASSERT_TRUE(moving_since(Clock::now() - 1s));
  std_msgs::msg::Bool on;
  on.data(true);
  estop_->write(on);
  const auto pressed = Clock::now();
  stream(2.0);
  Clock::time_point stopped{};
  for (const auto& c : cmds_)
    if (c.at >= pressed && c.linear == 0 && c.angular == 0) {
      stopped = c.at;
      break;
    }
  ASSERT_NE(stopped, Clock::time_point{});
  EXPECT_LE(std::chrono::duration<double>(stopped - pressed).count(), 0.3);
  EXPECT_FALSE(moving_since(stopped)) << "moved during the e-stop";
  EXPECT_EQ(last_status_.reason(), "e-stop");
  std_msgs::msg::Bool off;
  off.data(false);
  estop_->write(off);
  const auto released = Clock::now();
  stream(1.5);
  EXPECT_TRUE(moving_since(released));

  // SIGTERM: the last command it sends is zero, and it exits cleanly.
  node_->signal(SIGTERM);
  const auto st = node_->wait_for(10s);
  ASSERT_TRUE(st);
  EXPECT_TRUE(st->ok()) << st->describe();
  collect(300ms);
  ASSERT_FALSE(cmds_.empty());
  EXPECT_EQ(cmds_.back().linear, 0.0);
  EXPECT_EQ(cmds_.back().angular, 0.0);
}

TEST_F(DeployNodeTest, WithStampedItSendsTwistStampedInTheBaseFrameOnTheWallClock) {
  start(test_domain(2), "/t/camera", {"--stamped"}, true);
  wait_camera_matched();
  const auto t0 = Clock::now();
  stream(2.0);
  EXPECT_TRUE(moving_since(t0));
  EXPECT_EQ(last_stamped_.header().frame_id(), "base_footprint");
  const double stamp_s = last_stamped_.header().stamp().sec() + last_stamped_.header().stamp().nanosec() * 1e-9;
  const double wall_s = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  EXPECT_NEAR(stamp_s, wall_s, 5.0);
}

TEST_F(DeployNodeTest, ACycloneDdsCameraDrivesIt) {
  const int domain = test_domain(1);
  start(domain, "/interop_camera/image_raw");
  follow::proc::SpawnOptions so;
  so.capture_stdout = true;
  follow::proc::Child camera({CYCLONE_PEER, "--mode", "camera", "--domain", std::to_string(domain), "--timeout", "8"}, so);
  const auto t0 = Clock::now();
  collect(7000ms);
  EXPECT_TRUE(moving_since(t0)) << "no command from the Cyclone camera's frames";
  EXPECT_GT(last_status_.policy_steps(), 5u);
  EXPECT_EQ(last_status_.frames_rejected(), 0u) << last_status_.last_rejection();
  camera.wait_for(10s);
}

}  // namespace
