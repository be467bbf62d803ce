#pragma once
// The values both sides of the interoperability tests agree on, field by field.
// Plain constants only: the Fast DDS side fills its C++ types from them, the Cyclone
// side checks its C structs against them.
#include <cstddef>
#include <cstdint>

namespace interop {

inline constexpr const char* kCycloneConfig =
    "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/>"
    "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
    "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>"
    "<Peers><Peer Address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";

// The namespace our Fast DDS writers publish under; /clock and /tf stay global, as in ROS.
inline constexpr const char* kNamespace = "/interop";

inline constexpr std::int32_t kStampSec = 1234;
inline constexpr std::uint32_t kStampNanosec = 500000000u;

// geometry_msgs/Twist written by us.
inline constexpr double kTwistLinear[3] = {0.8, -0.125, 0.0625};
inline constexpr double kTwistAngular[3] = {0.01, -0.02, -0.7};
// geometry_msgs/Twist written by the Cyclone peer on /cmd_vel (the "rotate left" action).
inline constexpr double kPeerTwistLinear[3] = {0.05, 0.0, 0.0};
inline constexpr double kPeerTwistAngular[3] = {0.0, 0.0, 0.7};

// sensor_msgs/Image.
inline constexpr std::uint32_t kImageHeight = 128;
inline constexpr std::uint32_t kImageWidth = 160;  // not square: height and width cannot swap unseen
inline constexpr const char* kImageEncoding = "rgb8";
inline constexpr const char* kImageFrame = "head_camera_rgb_optical_frame";
inline constexpr std::uint32_t kImageStep = kImageWidth * 3;
inline constexpr std::size_t kImageBytes = std::size_t{kImageHeight} * kImageStep;
inline constexpr std::uint8_t image_byte(std::size_t i) {
  return static_cast<std::uint8_t>((i * 131u + 17u) % 251u);
}

// nav_msgs/Odometry.
inline constexpr const char* kOdomFrame = "odom";
inline constexpr const char* kOdomChild = "base_footprint";
inline constexpr double kOdomPosition[3] = {1.5, -2.25, 0.0};
inline constexpr double kOdomOrientation[4] = {0.0, 0.0, 0.6, 0.8};
inline constexpr double kOdomLinear[3] = {0.8, 0.0, 0.0};
inline constexpr double kOdomAngular[3] = {0.0, 0.0, -0.7};
inline constexpr double pose_covariance(std::size_t i) { return 0.5 * static_cast<double>(i); }
inline constexpr double twist_covariance(std::size_t i) { return -0.25 * static_cast<double>(i) - 1.0; }

// geometry_msgs/PoseStamped (the person).
inline constexpr const char* kPoseFrame = "world";
inline constexpr double kPosePosition[3] = {3.0, 4.0, 0.0};
inline constexpr double kPoseOrientation[4] = {0.0, 0.0, -0.28, 0.96};

// tf2_msgs/TFMessage: two transforms.
inline constexpr std::size_t kTfCount = 2;
inline constexpr const char* kTfParent[kTfCount] = {"odom", "base_footprint"};
inline constexpr const char* kTfChild[kTfCount] = {"base_footprint", "head_camera_link"};
inline constexpr double kTfTranslation[kTfCount][3] = {{1.5, -2.25, 0.0}, {0.0, 0.0, 1.1}};
inline constexpr double kTfRotation[kTfCount][4] = {{0.0, 0.0, 0.6, 0.8}, {0.0, 0.0, 0.0, 1.0}};

}  // namespace interop
