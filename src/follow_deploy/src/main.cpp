// follow_deploy: the command line of the deploy node (deploy_node.hpp).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "a2c_agent/allocator.hpp"
#include "deploy_node.hpp"
#include "follow_dds/process.hpp"
#include "follow_node/node_main.hpp"
#include "sim_bridge/robot_model.hpp"

namespace {

std::string shipped_policy() {
  namespace fs = std::filesystem;
  const fs::path p = fs::path(follow::proc::executable_dir()) / ".." / ".." / "a2c_agent" / "share" / "a2c_agent" /
                     "policy" / "follow_a2c.pt";
  return fs::is_regular_file(p) ? fs::weakly_canonical(p).string() : std::string();
}

}  // namespace

int main(int argc, char** argv) {
  // The policy's tensors kept between frames rather than faulted in again (a2c_agent's setting).
  if (!follow::a2c::keep_freed_memory())
    std::fprintf(stderr, "follow_deploy: glibc refused a malloc setting; tensors may be faulted in on every frame\n");
  namespace deploy = follow::deploy;
  CLI::App app{"follow_deploy: a trained following policy on a robot's ROS 2 topics, behind a safety layer"};
  follow::node::NodeFlags flags{"follow_deploy", {}, {}, "default", {}};
  deploy::DeployOptions o;
  o.policy = shipped_policy();
  std::string urdf = FOLLOW_DEFAULT_URDF, vertical = "stretch", between = "hold";
  double camera_hfov_deg = 0.0, search_angle_deg = 180.0;
  std::optional<double> max_linear, max_angular, frame_timeout;
  follow::node::add_node_flags(app, flags);
  app.add_option("--policy", o.policy, "policy file (default: the shipped one)")->capture_default_str();
  app.add_option("--camera-topic", o.camera_topic, "sensor_msgs/Image in (best effort)")->capture_default_str();
  app.add_option("--cmd-topic", o.cmd_topic, "velocity command out")->capture_default_str();
  app.add_flag("--stamped", o.stamped, "publish geometry_msgs/TwistStamped (Jazzy's controllers) instead of Twist");
  app.add_option("--cmd-frame", o.cmd_frame, "TwistStamped's frame_id")->capture_default_str();
  app.add_option("--estop-topic", o.estop_topic, "std_msgs/Bool: true stops and latches, false releases")
      ->capture_default_str();
  app.add_option("--reset-topic", o.reset_topic, "std_msgs/Empty: clears the policy's memory (a new person, a new walk)")
      ->capture_default_str();
  app.add_option("--status-topic", o.status_topic, "follow_msgs/DeployStatus out")->capture_default_str();
  app.add_option("--urdf", urdf, "robot description: speed limits and the camera's field of view")->capture_default_str();
  app.add_option("--camera-hfov-deg", camera_hfov_deg, "the camera's horizontal field of view (default: the URDF's)")
      ->check(CLI::Range(1.0, 179.0));
  app.add_option("--vertical", vertical, "rows short of the policy's vertical field: stretch or pad")
      ->capture_default_str()->check(CLI::IsMember({"stretch", "pad"}));
  app.add_option("--control-period", o.safety.control_period, "s between policy steps (the training's)")
      ->capture_default_str()->check(CLI::Range(0.01, 10.0));
  app.add_option("--publish-rate", o.publish_rate, "Hz of commands between steps (0: at steps and changes only)")
      ->capture_default_str()->check(CLI::Range(0.0, 1000.0));
  app.add_option("--between", between, "between steps: hold (toward the target within the limits) or ramp (over a period)")
      ->capture_default_str()->check(CLI::IsMember({"hold", "ramp"}));
  app.add_option("--max-linear", max_linear, "m/s forward (default: the URDF's wheels, at most 1)")->check(CLI::PositiveNumber);
  app.add_option("--max-angular", max_angular, "rad/s (default: the URDF's wheels, at most 1)")->check(CLI::PositiveNumber);
  app.add_option("--max-linear-accel", o.safety.limits.max_linear_accel, "m/s^2")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--max-angular-accel", o.safety.limits.max_angular_accel, "rad/s^2")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--frame-timeout", frame_timeout, "s without a fresh frame before stopping (default: two control periods)")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-frame-age", o.safety.max_frame_age,
                 "s: a frame stamped longer ago than this by our wall clock is not fresh (0: not judged; only with "
                 "the camera's clock in step with ours)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--resume-frames", o.safety.resume_frames, "fresh frames after a stale stop before moving again")
      ->capture_default_str()->check(CLI::Range(1, 1000));
  app.add_option("--lost-steps", o.safety.lost_steps, "steps without seeing the person before searching (0: never)")
      ->capture_default_str()->check(CLI::Range(0, 100000));
  app.add_option("--search-angle-deg", search_angle_deg, "the most a search turns in place")
      ->capture_default_str()->check(CLI::Range(0.0, 720.0));
  app.add_option("--search-speed", o.safety.search_speed, "rad/s of the search turn")->capture_default_str()->check(CLI::NonNegativeNumber);
  bool no_detector = false;
  app.add_flag("--no-detector", no_detector, "no person estimate: the person-lost rule never fires");
  app.add_option("--threads", o.threads, "LibTorch's and OpenCV's threads")->capture_default_str()->check(CLI::Range(1, 64));
  app.add_option("--harness", o.harness,
                 "the workspace's deploy check only: episode control and heartbeats in this namespace");
  CLI11_PARSE(app, argc, argv);
  return follow::node::run_node(flags, false, [&](follow::dds::Participant& p) {
    if (o.policy.empty()) throw std::runtime_error("no shipped policy is installed (build a2c_agent), or name one with --policy");
    const auto robot = follow::sim::load_robot_model(urdf);
    const double wheel_linear = robot.max_linear_speed();
    const double wheel_angular = 2.0 * wheel_linear / robot.wheel_separation;
    o.safety.limits.max_linear = max_linear.value_or(std::min(wheel_linear, 1.0));
    o.safety.limits.max_angular = max_angular.value_or(std::min(wheel_angular, 1.0));
    if (o.safety.limits.max_linear > wheel_linear + 1e-9)
      throw std::runtime_error("--max-linear " + std::to_string(*max_linear) + " m/s exceeds what " + urdf +
                               "'s wheels allow (" + std::to_string(wheel_linear) + " m/s)");
    if (o.safety.limits.max_angular > wheel_angular + 1e-9)
      throw std::runtime_error("--max-angular " + std::to_string(*max_angular) + " rad/s exceeds what " + urdf +
                               "'s wheels allow (" + std::to_string(wheel_angular) + " rad/s)");
    o.safety.frame_timeout = frame_timeout.value_or(2.0 * o.safety.control_period);
    o.safety.search_angle = search_angle_deg * M_PI / 180.0;
    o.safety.between = between == "ramp" ? deploy::Between::kRamp : deploy::Between::kHold;
    if (auto why = deploy::check_options(o.safety); !why.empty()) throw std::runtime_error(why);
    o.input.camera_hfov = camera_hfov_deg > 0 ? camera_hfov_deg * M_PI / 180.0 : robot.camera.horizontal_fov;
    // The policy saw what the workspace's own camera sees: that URDF's field of view.
    o.input.policy_hfov = follow::sim::load_robot_model(FOLLOW_DEFAULT_URDF).camera.horizontal_fov;
    o.input.vertical = vertical == "pad" ? deploy::VerticalFit::kPad : deploy::VerticalFit::kStretch;
    o.detector = !no_detector;
    deploy::set_image_threads(o.threads);
    const auto crop = deploy::plan_crop(640, 480, o.input);
    if (crop.narrower)
      std::fprintf(stderr,
                   "follow_deploy: the camera's %.1f degrees are narrower than the policy's %.1f: the policy sees the "
                   "whole frame, people look nearer and wider than in training\n",
                   o.input.camera_hfov * 180 / M_PI, o.input.policy_hfov * 180 / M_PI);
    return deploy::run_deploy(p, o);
  });
}
