#include <gtest/gtest.h>

#include "follow_dds/names.hpp"

namespace follow::dds {
namespace {

TEST(RosNames, NamespacedTopicMapsToRtPrefix) {
  EXPECT_EQ(ros_to_dds_topic("/env3", "cmd_vel"), "rt/env3/cmd_vel");
  EXPECT_EQ(ros_to_dds_topic("/", "cmd_vel"), "rt/cmd_vel");
  EXPECT_EQ(ros_to_dds_topic("", "cmd_vel"), "rt/cmd_vel");
  EXPECT_EQ(ros_to_dds_topic("env3", "camera/image_raw"), "rt/env3/camera/image_raw");
  EXPECT_THROW(ros_to_dds_topic("/env3/", "odom"), InvalidName);  // as rcl: no trailing slash
}

TEST(RosNames, AbsoluteNameIgnoresNamespace) {
  EXPECT_EQ(ros_to_dds_topic("/env3", "/clock"), "rt/clock");
  EXPECT_EQ(qualify_ros_name("/a/b", "/tf"), "/tf");
}

TEST(RosNames, RejectsWhatRosRejects) {
  for (const char* bad : {"", "1abc", "/env/1x", "a//b", "a/", "cmd-vel", "a b", "a__b", "~/x"}) {
    EXPECT_THROW(validate_ros_name(bad), InvalidName) << "'" << bad << "'";
  }
  for (const char* good : {"cmd_vel", "/cmd_vel", "/env3/camera/image_raw", "_hidden", "a1/b2"}) {
    EXPECT_NO_THROW(validate_ros_name(good)) << "'" << good << "'";
  }
}

TEST(RosNames, ErrorNamesTheOffendingTextAndRule) {
  try {
    ros_to_dds_topic("/env0", "camera/9image");
    FAIL() << "no exception";
  } catch (const InvalidName& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("camera/9image"), std::string::npos) << what;
    EXPECT_NE(what.find("digit"), std::string::npos) << what;
  }
  try {
    ros_to_dds_topic("/bad ns", "odom");
    FAIL() << "no exception";
  } catch (const InvalidName& e) {
    EXPECT_NE(std::string(e.what()).find("namespace"), std::string::npos) << e.what();
  }
}

TEST(RosNames, TypeNamesRoundTrip) {
  EXPECT_EQ(ros_to_dds_type("geometry_msgs/msg/Twist"), "geometry_msgs::msg::dds_::Twist_");
  EXPECT_EQ(dds_to_ros_type("geometry_msgs::msg::dds_::Twist_"), "geometry_msgs/msg/Twist");
  EXPECT_EQ(dds_to_ros_type("follow_msgs::msg::dds_::StepReward_"), "follow_msgs/msg/StepReward");
  EXPECT_FALSE(dds_to_ros_type("MyPlainType").has_value());
  EXPECT_THROW(ros_to_dds_type("Twist"), InvalidName);
}

TEST(RosNames, DdsTopicBackToRos) {
  EXPECT_EQ(dds_to_ros_topic("rt/env0/odom"), "/env0/odom");
  EXPECT_FALSE(dds_to_ros_topic("ros_discovery_info").has_value());
  EXPECT_FALSE(dds_to_ros_topic("rq/foo").has_value());
}

}  // namespace
}  // namespace follow::dds
