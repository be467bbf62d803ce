// Interoperability with Cyclone DDS, the vendor behind rmw_cyclonedds: our Fast DDS
// writers and readers on rt/ topics with ROS QoS against a peer built by idlc from the
// same IDL, in another process, over the loopback interface.
#include <gtest/gtest.h>
#include <unistd.h>

#include <thread>

#include "follow_dds/participant.hpp"
#include "follow_dds/process.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "interop_values.hpp"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "rosgraph_msgs/msg/ClockPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"

namespace {

using namespace std::chrono_literals;
using follow::dds::Participant;
using follow::dds::QosPreset;

int test_domain(int offset) { return 1 + static_cast<int>((getpid() * 3 + offset) % 99); }

follow::dds::ParticipantOptions options(int domain) {
  follow::dds::ParticipantOptions o;
  o.name = "interop_fastdds";
  o.domain_id = domain;
  o.ros_namespace = interop::kNamespace;
  o.localhost_only = true;
  return o;
}

follow::proc::Child spawn_peer(const char* mode, int domain, double timeout_s) {
  follow::proc::SpawnOptions spawn;
  spawn.capture_stdout = true;
  return follow::proc::Child({CYCLONE_PEER, "--mode", mode, "--domain", std::to_string(domain),
                              "--timeout", std::to_string(timeout_s)},
                             spawn);
}

template <class V>
void set3(V& v, const double (&a)[3]) { v.x(a[0]); v.y(a[1]); v.z(a[2]); }
template <class Q>
void set4(Q& q, const double (&a)[4]) { q.x(a[0]); q.y(a[1]); q.z(a[2]); q.w(a[3]); }
template <class H>
void stamp(H& h, const char* frame) {
  h.stamp().sec(interop::kStampSec);
  h.stamp().nanosec(interop::kStampNanosec);
  h.frame_id(frame);
}

TEST(CycloneInterop, CycloneReadsEveryFieldWeWrite) {
  using namespace interop;
  const int domain = test_domain(0);
  Participant p(options(domain));
  auto twist_w = p.make_writer<geometry_msgs::msg::TwistPubSubType>("cmd_vel", QosPreset::kDefault);
  auto image_w = p.make_writer<sensor_msgs::msg::ImagePubSubType>("camera/image_raw", QosPreset::kDefault);
  auto odom_w = p.make_writer<nav_msgs::msg::OdometryPubSubType>("odom", QosPreset::kDefault);
  auto clock_w = p.make_writer<rosgraph_msgs::msg::ClockPubSubType>("/clock", QosPreset::kClock);
  auto pose_w = p.make_writer<geometry_msgs::msg::PoseStampedPubSubType>("person/pose", QosPreset::kDefault);
  auto tf_w = p.make_writer<tf2_msgs::msg::TFMessagePubSubType>("/tf", QosPreset::kDefault);

  geometry_msgs::msg::Twist twist;
  set3(twist.linear(), kTwistLinear);
  set3(twist.angular(), kTwistAngular);

  sensor_msgs::msg::Image image;
  stamp(image.header(), kImageFrame);
  image.height(kImageHeight);
  image.width(kImageWidth);
  image.encoding(kImageEncoding);
  image.is_bigendian(0);
  image.step(kImageStep);
  image.data().resize(kImageBytes);
  for (std::size_t i = 0; i < kImageBytes; ++i) image.data()[i] = image_byte(i);

  nav_msgs::msg::Odometry odom;
  stamp(odom.header(), kOdomFrame);
  odom.child_frame_id(kOdomChild);
  set3(odom.pose().pose().position(), kOdomPosition);
  set4(odom.pose().pose().orientation(), kOdomOrientation);
  for (std::size_t i = 0; i < 36; ++i) {
    odom.pose().covariance()[i] = pose_covariance(i);
    odom.twist().covariance()[i] = twist_covariance(i);
  }
  set3(odom.twist().twist().linear(), kOdomLinear);
  set3(odom.twist().twist().angular(), kOdomAngular);

  rosgraph_msgs::msg::Clock clock;
  clock.clock().sec(kStampSec);
  clock.clock().nanosec(kStampNanosec);

  geometry_msgs::msg::PoseStamped pose;
  stamp(pose.header(), kPoseFrame);
  set3(pose.pose().position(), kPosePosition);
  set4(pose.pose().orientation(), kPoseOrientation);

  tf2_msgs::msg::TFMessage tf;
  for (std::size_t i = 0; i < kTfCount; ++i) {
    geometry_msgs::msg::TransformStamped t;
    stamp(t.header(), kTfParent[i]);
    t.child_frame_id(kTfChild[i]);
    set3(t.transform().translation(), kTfTranslation[i]);
    set4(t.transform().rotation(), kTfRotation[i]);
    tf.transforms().push_back(t);
  }

  auto peer = spawn_peer("receive", domain, 30.0);
  twist_w.wait_for_matched(1, 20s);
  image_w.wait_for_matched(1, 20s);
  odom_w.wait_for_matched(1, 20s);
  clock_w.wait_for_matched(1, 20s);
  pose_w.wait_for_matched(1, 20s);
  tf_w.wait_for_matched(1, 20s);
  // Keep publishing until the peer has taken one of each (/clock is best effort).
  std::optional<follow::proc::ExitStatus> status;
  for (int i = 0; i < 600 && !status; ++i) {
    twist_w.write(twist);
    image_w.write(image);
    odom_w.write(odom);
    clock_w.write(clock);
    pose_w.write(pose);
    tf_w.write(tf);
    status = peer.wait_for(50ms);
  }
  const std::string out = peer.read_output(2s);
  ASSERT_TRUE(status.has_value()) << "Cyclone peer did not finish; it printed:\n" << out;
  EXPECT_TRUE(status->ok()) << status->describe() << "; it printed:\n" << out;
  for (const char* line : {"OK /interop/cmd_vel [geometry_msgs::msg::dds_::Twist_]",
                           "OK /interop/camera/image_raw [sensor_msgs::msg::dds_::Image_]",
                           "OK /interop/odom [nav_msgs::msg::dds_::Odometry_]",
                           "OK /clock [rosgraph_msgs::msg::dds_::Clock_]",
                           "OK /interop/person/pose [geometry_msgs::msg::dds_::PoseStamped_]",
                           "OK /tf [tf2_msgs::msg::dds_::TFMessage_]"}) {
    EXPECT_NE(out.find(line), std::string::npos) << "missing '" << line << "' in:\n" << out;
  }
}

TEST(CycloneInterop, WeReadTwistTheCyclonePeerWrites) {
  const int domain = test_domain(1);
  auto o = options(domain);
  o.ros_namespace = "/";
  Participant p(o);
  auto reader = p.make_reader<geometry_msgs::msg::TwistPubSubType>("cmd_vel", QosPreset::kDefault);
  ASSERT_EQ(reader.topic(), "rt/cmd_vel");
  auto peer = spawn_peer("publish", domain, 30.0);
  reader.wait_for_matched(1, 20s);
  ASSERT_TRUE(reader.wait_for_data(20s)) << "no Twist from the Cyclone peer";
  geometry_msgs::msg::Twist got;
  ASSERT_TRUE(reader.take(got));
  EXPECT_EQ(got.linear().x(), interop::kPeerTwistLinear[0]);
  EXPECT_EQ(got.linear().y(), interop::kPeerTwistLinear[1]);
  EXPECT_EQ(got.linear().z(), interop::kPeerTwistLinear[2]);
  EXPECT_EQ(got.angular().x(), interop::kPeerTwistAngular[0]);
  EXPECT_EQ(got.angular().y(), interop::kPeerTwistAngular[1]);
  EXPECT_EQ(got.angular().z(), interop::kPeerTwistAngular[2]);
  peer.stop();
}

TEST(CycloneInterop, PeerListsOurTopicsAsRos2TopicListWould) {
  const int domain = test_domain(2);
  Participant p(options(domain));
  auto twist_w = p.make_writer<geometry_msgs::msg::TwistPubSubType>("/cmd_vel", QosPreset::kDefault);
  auto image_w = p.make_writer<sensor_msgs::msg::ImagePubSubType>("camera/image_raw", QosPreset::kSensorData);
  auto odom_r = p.make_reader<nav_msgs::msg::OdometryPubSubType>("odom", QosPreset::kDefault);
  auto clock_w = p.make_writer<rosgraph_msgs::msg::ClockPubSubType>("/clock", QosPreset::kClock);
  auto peer = spawn_peer("list", domain, 3.0);
  const auto status = peer.wait_for(30s);
  const std::string out = peer.read_output(2s);
  ASSERT_TRUE(status && status->ok()) << out;
  for (const char* line : {"/cmd_vel [geometry_msgs/msg/Twist]",
                           "/interop/camera/image_raw [sensor_msgs/msg/Image]",
                           "/interop/odom [nav_msgs/msg/Odometry]", "/clock [rosgraph_msgs/msg/Clock]"}) {
    EXPECT_NE(out.find(line), std::string::npos) << "missing '" << line << "' in:\n" << out;
  }
  std::printf("%s", out.c_str());
}

TEST(CycloneInterop, PeerListsOurNodesFromRosDiscoveryInfoAsRos2NodeListWould) {
  const int domain = test_domain(3);
  follow::dds::ParticipantOptions a = options(domain);
  a.name = "sim_bridge";
  a.ros_namespace = "/env0";
  Participant sim(a);
  auto odom_w = sim.make_writer<nav_msgs::msg::OdometryPubSubType>("odom", QosPreset::kDefault);
  auto image_w = sim.make_writer<sensor_msgs::msg::ImagePubSubType>("camera/image_raw", QosPreset::kDefault);
  auto cmd_r = sim.make_reader<geometry_msgs::msg::TwistPubSubType>("cmd_vel", QosPreset::kDefault);
  follow::dds::ParticipantOptions b = options(domain);
  b.name = "policy";
  b.ros_namespace = "/";
  Participant policy(b);
  auto cmd_w = policy.make_writer<geometry_msgs::msg::TwistPubSubType>("/env0/cmd_vel", QosPreset::kDefault);
  // The peer joins after the announcements: transient local hands it the latest of each.
  auto peer = spawn_peer("nodes", domain, 4.0);
  const auto status = peer.wait_for(30s);
  const std::string out = peer.read_output(2s);
  ASSERT_TRUE(status && status->ok()) << out;
  auto guid_hex = [](Participant& p) {
    const auto g = p.native()->guid();
    std::string s;
    char c[3];
    for (auto v : g.guidPrefix.value) std::snprintf(c, sizeof c, "%02x", v), s += c;
    for (auto v : g.entityId.value) std::snprintf(c, sizeof c, "%02x", v), s += c;
    return s;
  };
  for (const std::string& line : {"NODE /env0/sim_bridge readers 1 writers 2 participant " + guid_hex(sim) +
                                     " padding 0000000000000000",
                                 "NODE /policy readers 0 writers 1 participant " + guid_hex(policy) +
                                     " padding 0000000000000000",
                                 "PARTICIPANT " + guid_hex(sim) + " userdata enclave=/;",
                                 "PARTICIPANT " + guid_hex(policy) + " userdata enclave=/;"})
    EXPECT_NE(out.find(line + "\n"), std::string::npos) << "missing '" << line << "' in:\n" << out;
  std::printf("%s", out.c_str());
}

}  // namespace
