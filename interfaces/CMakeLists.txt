cmake_minimum_required(VERSION 3.22)
project(follow_interfaces CXX)
find_package(follow_cmake REQUIRED)

# Every message, one file each, laid out as ROS lays them out: <pkg>/msg/<Name>.idl.
set(FOLLOW_IDL_FILES
  builtin_interfaces/msg/Time.idl
  std_msgs/msg/Header.idl
  std_msgs/msg/Bool.idl
  std_msgs/msg/Empty.idl
  sensor_msgs/msg/Image.idl
  geometry_msgs/msg/Vector3.idl
  geometry_msgs/msg/Point.idl
  geometry_msgs/msg/Quaternion.idl
  geometry_msgs/msg/Pose.idl
  geometry_msgs/msg/PoseStamped.idl
  geometry_msgs/msg/Twist.idl
  geometry_msgs/msg/TwistStamped.idl
  geometry_msgs/msg/PoseWithCovariance.idl
  geometry_msgs/msg/TwistWithCovariance.idl
  geometry_msgs/msg/Transform.idl
  geometry_msgs/msg/TransformStamped.idl
  tf2_msgs/msg/TFMessage.idl
  nav_msgs/msg/Odometry.idl
  rosgraph_msgs/msg/Clock.idl
  rmw_dds_common/msg/Gid.idl
  rmw_dds_common/msg/NodeEntitiesInfo.idl
  rmw_dds_common/msg/ParticipantEntitiesInfo.idl
  follow_msgs/msg/EpisodeControl.idl
  follow_msgs/msg/StepReward.idl
  follow_msgs/msg/EpisodeMetrics.idl
  follow_msgs/msg/EndpointStatus.idl
  follow_msgs/msg/NodeStatus.idl
  follow_msgs/msg/Contact.idl
  follow_msgs/msg/Contacts.idl
  follow_msgs/msg/PersonGait.idl
  follow_msgs/msg/DeployStatus.idl
)

follow_generate_fastdds(TARGET follow_interfaces
  IDL_ROOT "${CMAKE_CURRENT_SOURCE_DIR}"
  FILES ${FOLLOW_IDL_FILES})

# The IDL itself is installed too, for peers built from the same layouts (the Cyclone
# DDS interoperability tests, a ROS package of follow_msgs).
foreach(file IN LISTS FOLLOW_IDL_FILES)
  get_filename_component(dir ${file} DIRECTORY)
  install(FILES ${file} DESTINATION ${CMAKE_INSTALL_DATADIR}/${PROJECT_NAME}/idl/${dir})
endforeach()
string(REPLACE ";" " " idl_list "${FOLLOW_IDL_FILES}")
follow_export_package(DEPENDENCIES fastcdr fastrtps
  CONFIG_EXTRA "get_filename_component(FOLLOW_INTERFACES_IDL_DIR \"\${CMAKE_CURRENT_LIST_DIR}/../idl\" ABSOLUTE)\nset(FOLLOW_INTERFACES_IDL_FILES ${idl_list})")
