// Writers and readers through a real participant pair in one process.
#include <gtest/gtest.h>
#include <unistd.h>

#include "follow_dds/names.hpp"
#include "follow_dds/participant.hpp"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"

namespace follow::dds {
namespace {

using namespace std::chrono_literals;

int test_domain() { return 100 + static_cast<int>(getpid() % 100); }

ParticipantOptions options(const char* name, const char* ns = "/") {
  ParticipantOptions o;
  o.name = name;
  o.domain_id = test_domain();
  o.ros_namespace = ns;
  o.localhost_only = true;
  return o;
}

TEST(PubSub, TwistCrossesBetweenParticipantsUnderANamespace) {
  Participant a(options("pub", "/env3"));
  Participant b(options("sub", "/env3"));
  auto writer = a.make_writer<geometry_msgs::msg::TwistPubSubType>("cmd_vel", QosPreset::kDefault);
  auto reader = b.make_reader<geometry_msgs::msg::TwistPubSubType>("cmd_vel", QosPreset::kDefault);
  EXPECT_EQ(writer.topic(), "rt/env3/cmd_vel");
  EXPECT_EQ(writer.type_name(), "geometry_msgs::msg::dds_::Twist_");
  writer.wait_for_matched(1, 10s);
  reader.wait_for_matched(1, 10s);

  geometry_msgs::msg::Twist sent;
  sent.linear().x(0.8);
  sent.angular().z(-0.7);
  ASSERT_TRUE(writer.write(sent));
  ASSERT_TRUE(reader.wait_for_data(5s));
  geometry_msgs::msg::Twist got;
  ASSERT_TRUE(reader.take(got));
  EXPECT_DOUBLE_EQ(got.linear().x(), 0.8);
  EXPECT_DOUBLE_EQ(got.angular().z(), -0.7);
  EXPECT_FALSE(reader.take(got));
}

TEST(PubSub, ARemappedTopicGoesUnderItsNewNameAsRos2sDashR) {
  ParticipantOptions o = options("remapped", "/env0");
  o.remaps.insert(parse_remap("camera/image_raw:=/head_front_camera/rgb/image_raw", o.ros_namespace));
  o.remaps.insert(parse_remap("/env0/cmd_vel:=/mobile_base_controller/cmd_vel_unstamped", o.ros_namespace));
  Participant a(o);
  Participant b(options("plain"));
  auto writer = a.make_writer<geometry_msgs::msg::TwistPubSubType>("cmd_vel", QosPreset::kDefault);
  auto image = a.make_writer<sensor_msgs::msg::ImagePubSubType>("camera/image_raw", QosPreset::kDefault);
  auto other = a.make_writer<geometry_msgs::msg::TwistPubSubType>("other", QosPreset::kDefault);
  EXPECT_EQ(writer.topic(), "rt/mobile_base_controller/cmd_vel_unstamped");
  EXPECT_EQ(image.topic(), "rt/head_front_camera/rgb/image_raw");
  EXPECT_EQ(other.topic(), "rt/env0/other");  // not remapped: under the namespace
  auto reader = b.make_reader<geometry_msgs::msg::TwistPubSubType>("/mobile_base_controller/cmd_vel_unstamped",
                                                                    QosPreset::kDefault);
  writer.wait_for_matched(1, 10s);
  geometry_msgs::msg::Twist sent;
  sent.linear().x(0.3);
  ASSERT_TRUE(writer.write(sent));
  ASSERT_TRUE(reader.wait_for_data(5s));
  geometry_msgs::msg::Twist got;
  ASSERT_TRUE(reader.take(got));
  EXPECT_DOUBLE_EQ(got.linear().x(), 0.3);
}

TEST(PubSub, ABadRemappingIsNamed) {
  EXPECT_THROW(parse_remap("cmd_vel", "/"), ConfigError);
  EXPECT_THROW(parse_remap(":=/x", "/"), ConfigError);
  EXPECT_THROW(parse_remap("cmd_vel:=", "/"), ConfigError);
  EXPECT_THROW(parse_remap("cmd_vel:=/9bad", "/"), InvalidName);
  EXPECT_EQ(parse_remap("a:=b", "/ns").first, "/ns/a");
  EXPECT_EQ(parse_remap("a:=/b", "/ns").second, "/b");
}

TEST(PubSub, CameraSizedImageArrivesWhole) {
  Participant a(options("cam_pub"));
  Participant b(options("cam_sub"));
  auto writer = a.make_writer<sensor_msgs::msg::ImagePubSubType>("camera/image_raw", QosPreset::kDefault);
  auto reader = b.make_reader<sensor_msgs::msg::ImagePubSubType>("camera/image_raw", QosPreset::kDefault);
  writer.wait_for_matched(1, 10s);
  sensor_msgs::msg::Image img;
  img.height(480);
  img.width(640);
  img.encoding("rgb8");
  img.step(640 * 3);
  img.data().resize(640 * 480 * 3);
  for (std::size_t i = 0; i < img.data().size(); ++i) img.data()[i] = static_cast<uint8_t>(i * 7);
  ASSERT_TRUE(writer.write(img));
  ASSERT_TRUE(reader.wait_for_data(5s));
  sensor_msgs::msg::Image got;
  ASSERT_TRUE(reader.take(got));
  EXPECT_EQ(got.width(), 640u);
  EXPECT_EQ(got.encoding(), "rgb8");
  EXPECT_EQ(got.data(), img.data());
}

TEST(PubSub, MissingPeerTimesOutNamingTheTopic) {
  Participant a(options("lonely"));
  auto writer = a.make_writer<geometry_msgs::msg::TwistPubSubType>("nobody_listens", QosPreset::kDefault);
  const auto start = std::chrono::steady_clock::now();
  try {
    writer.wait_for_matched(1, 0.3s);
    FAIL() << "no timeout";
  } catch (const TimeoutError& e) {
    EXPECT_NE(std::string(e.what()).find("rt/nobody_listens"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
}

TEST(PubSub, SameTopicWithAnotherTypeIsRefused) {
  Participant a(options("mixed"));
  auto writer = a.make_writer<geometry_msgs::msg::TwistPubSubType>("x", QosPreset::kDefault);
  EXPECT_THROW(a.make_writer<sensor_msgs::msg::ImagePubSubType>("x", QosPreset::kDefault), DdsError);
  EXPECT_THROW(a.make_writer<sensor_msgs::msg::ImagePubSubType>("9x", QosPreset::kDefault), InvalidName);
}

}  // namespace
}  // namespace follow::dds
