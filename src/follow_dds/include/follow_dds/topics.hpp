#pragma once
// The topics of one environment instance, relative to its namespace (/env0, /env1, ...),
// named once here so that every node agrees. Types in brackets.
namespace follow::topics {

inline constexpr const char* kCmdVel = "cmd_vel";                  // [geometry_msgs/Twist]
inline constexpr const char* kCameraImage = "camera/image_raw";    // [sensor_msgs/Image]
inline constexpr const char* kOdom = "odom";                       // [nav_msgs/Odometry] ground truth
inline constexpr const char* kClock = "clock";                     // [rosgraph_msgs/Clock] this env's sim time
inline constexpr const char* kTf = "tf";                           // [tf2_msgs/TFMessage]
inline constexpr const char* kContacts = "contacts";               // [follow_msgs/Contacts] every step
inline constexpr const char* kPersonPose = "person/pose";          // [geometry_msgs/PoseStamped] world frame
inline constexpr const char* kPersonGait = "person/gait";          // [follow_msgs/PersonGait]
inline constexpr const char* kEpisodeControl = "episode/control";  // [follow_msgs/EpisodeControl]
inline constexpr const char* kStepReward = "reward";               // [follow_msgs/StepReward]
inline constexpr const char* kEpisodeMetrics = "episode/metrics";  // [follow_msgs/EpisodeMetrics]
inline constexpr const char* kNodeStatus = "status";               // [follow_msgs/NodeStatus] heartbeats

}  // namespace follow::topics
