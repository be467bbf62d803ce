#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "follow_bag/msg_definition.hpp"

using follow::bag::MessageDefinitions;

namespace {
const std::string kRule(80, '=');
}

TEST(MsgDefinition, ImageIsWrittenAsRosbag2WritesItsSchema) {
  const auto& d = MessageDefinitions::interfaces();
  EXPECT_EQ(d.schema("sensor_msgs/msg/Image"),
            "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\n"
            "uint32 step\nuint8[] data\n" +
                kRule + "\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" + kRule +
                "\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n");
}

TEST(MsgDefinition, ArraysSequencesConstantsAndDependenciesOnce) {
  const auto& d = MessageDefinitions::interfaces();
  const std::string pose = d.msg_text("geometry_msgs/msg/PoseWithCovariance");
  EXPECT_EQ(pose, "geometry_msgs/Pose pose\nfloat64[36] covariance\n");
  EXPECT_EQ(d.msg_text("tf2_msgs/msg/TFMessage"), "geometry_msgs/TransformStamped[] transforms\n");
  const std::string reward = d.msg_text("follow_msgs/msg/StepReward");
  EXPECT_EQ(reward.rfind("uint8 RUNNING=0\n", 0), 0u) << reward;
  EXPECT_NE(reward.find("uint8 CAUSE_ABORTED=6\n"), std::string::npos) << reward;
  EXPECT_NE(reward.find("bool person_in_view\n"), std::string::npos) << reward;
  EXPECT_NE(reward.find("float64 reward\n"), std::string::npos) << reward;
  // Odometry: Header, then Time once although Header and nothing else need it.
  const std::string odom = d.schema("nav_msgs/msg/Odometry");
  for (const char* dep : {"MSG: std_msgs/Header\n", "MSG: builtin_interfaces/Time\n",
                          "MSG: geometry_msgs/PoseWithCovariance\n", "MSG: geometry_msgs/Quaternion\n",
                          "MSG: geometry_msgs/Vector3\n"}) {
    const auto at = odom.find(dep);
    ASSERT_NE(at, std::string::npos) << dep << odom;
    EXPECT_EQ(odom.find(dep, at + 1), std::string::npos) << dep << " twice";
  }
}

TEST(MsgDefinition, StampedTypesAreKnownFromTheirFirstMember) {
  const auto& d = MessageDefinitions::interfaces();
  EXPECT_TRUE(d.starts_with_stamp("sensor_msgs/msg/Image"));
  EXPECT_TRUE(d.starts_with_stamp("rosgraph_msgs/msg/Clock"));
  EXPECT_TRUE(d.starts_with_stamp("follow_msgs/msg/StepReward"));
  EXPECT_FALSE(d.starts_with_stamp("geometry_msgs/msg/Twist"));
  EXPECT_FALSE(d.starts_with_stamp("tf2_msgs/msg/TFMessage"));
  EXPECT_THROW(d.type("sensor_msgs/msg/PointCloud2"), std::out_of_range);
}

TEST(MsgDefinition, IdlOutsideTheSubsetIsRefusedNamingFileAndLine) {
  auto error_of = [](const std::map<std::string, std::string>& files) {
    try {
      MessageDefinitions d(files);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of({{"a/msg/A.idl", "module a {\n  module msg {\n    union U { };\n  };\n};\n"}}),
            "a/msg/A.idl:3: 'union' is not in the IDL subset read here (module, struct, typedef, const)");
  EXPECT_EQ(error_of({{"a/msg/A.idl", "module a { module msg {\n struct A {\n  b::msg::B b;\n };\n}; };\n"}}),
            "a/msg/A.idl:3: unknown type 'b::msg::B' (its IDL must come first)");
  EXPECT_NE(error_of({{"a/msg/A.idl", "module a { module msg { struct A { int32 x; }; }; };\n/* open"}}).find(
                "a/msg/A.idl:2: unterminated comment"),
            std::string::npos);
  // Files in any order: a type may come from a file later in the list.
  MessageDefinitions d({{"a/msg/A.idl", "module a { module msg { struct A { b::msg::B b; sequence<int32, 4> v; string<8> s; }; }; };"},
                        {"b/msg/B.idl", "module b { module msg { struct B { octet x; }; }; };"}});
  EXPECT_EQ(d.schema("a/msg/A"), "b/B b\nint32[<=4] v\nstring<=8 s\n" + kRule + "\nMSG: b/B\nbyte x\n");
}
