# A ROS 2 package of follow_msgs for users who want `ros2 topic echo` on our own topics.
# Copy this folder (following the msg link) into a ROS 2 workspace and remove
# COLCON_IGNORE there:  cp -rL interfaces/ros/follow_msgs ~/ros2_ws/src/
cmake_minimum_required(VERSION 3.8)
project(follow_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/EpisodeControl.idl"
  "msg/StepReward.idl"
  "msg/EpisodeMetrics.idl"
  "msg/EndpointStatus.idl"
  "msg/NodeStatus.idl"
  "msg/Contact.idl"
  "msg/Contacts.idl"
  "msg/PersonGait.idl"
  "msg/DeployStatus.idl"
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs)
ament_export_dependencies(rosidl_default_runtime)
ament_package()
