#pragma once
// follow_deploy's node: a policy on a robot's live topics behind the safety layer
// (deploy_node.cpp); main.cpp is its command line.
#include <optional>
#include <string>

#include "follow_deploy/image_input.hpp"
#include "follow_deploy/safety.hpp"
#include "follow_dds/participant.hpp"

namespace follow::deploy {

struct DeployOptions {
  std::string policy;  ///< the policy file
  std::string camera_topic = "/head_front_camera/rgb/image_raw";
  std::string cmd_topic = "/mobile_base_controller/cmd_vel_unstamped";
  bool stamped = false;                  ///< geometry_msgs/TwistStamped instead of Twist
  std::string cmd_frame = "base_footprint";  ///< TwistStamped's frame_id
  std::string estop_topic = "/follow_deploy/estop";
  std::string reset_topic = "/follow_deploy/reset";
  std::string status_topic = "/follow_deploy/status";
  double publish_rate = 20.0;  ///< Hz of commands between policy steps (0: only at steps and changes)
  int threads = 1;             ///< LibTorch threads
  bool detector = true;        ///< the HOG person detector as the person-lost estimate
  InputOptions input;
  SafetyOptions safety;
  /// For the workspace's own deploy check only: take episode control from this namespace
  /// (a RESET resets the policy, as the reset topic does) and report heartbeats there as
  /// the run's policy. Empty on a robot.
  std::string harness;
};

/// Runs until SIGINT or SIGTERM, then publishes zero velocity and returns 0.
int run_deploy(dds::Participant& participant, const DeployOptions& options);

}  // namespace follow::deploy
