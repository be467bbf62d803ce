#pragma once
// ROS 2 names on the DDS wire: validation, namespacing and the rt/ and dds_ manglings.
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace follow::dds {

/// A name that breaks ROS 2 naming rules; what() names the offending text and the rule.
class InvalidName : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Checks a ROS topic name or namespace: tokens of [A-Za-z0-9_] separated by '/', none
/// starting with a digit, no empty token, no "__", no trailing '/'. `what` says what the
/// name is ("topic", "namespace") for the error. Throws InvalidName.
void validate_ros_name(std::string_view name, std::string_view what = "topic");

/// The fully qualified ROS name of `name` under namespace `ns` ("/env3" + "cmd_vel" is
/// "/env3/cmd_vel"); an absolute name ignores the namespace. Both are validated.
std::string qualify_ros_name(std::string_view ns, std::string_view name);

/// The DDS topic of a ROS topic: "rt" + the fully qualified name ("/cmd_vel" -> "rt/cmd_vel").
std::string ros_to_dds_topic(std::string_view ns, std::string_view name);

/// The ROS topic of a DDS topic ("rt/cmd_vel" -> "/cmd_vel"), or nothing for non-ROS topics.
std::optional<std::string> dds_to_ros_topic(std::string_view dds_topic);

/// "geometry_msgs/msg/Twist" -> "geometry_msgs::msg::dds_::Twist_".
std::string ros_to_dds_type(std::string_view ros_type);

/// "geometry_msgs::msg::dds_::Twist_" -> "geometry_msgs/msg/Twist", or nothing if the DDS
/// type name is not a ROS one.
std::optional<std::string> dds_to_ros_type(std::string_view dds_type);

}  // namespace follow::dds
