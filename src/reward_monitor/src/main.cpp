// reward_monitor: the judge of every step (Eq. 1, termination, metrics) of one
// environment instance, over DDS.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>

#include "follow_dds/participant.hpp"
#include "follow_node/node_main.hpp"
#include "reward_monitor_node.hpp"

int main(int argc, char** argv) {
  namespace dds = follow::dds;
  namespace reward = follow::reward;
  namespace node = follow::node;
  CLI::App app{"reward_monitor: Eq. 1 reward, episode termination and following metrics over DDS"};
  node::NodeFlags flags{"reward_monitor", {}, {}, "default", {}};
  std::string csv;
  std::string alpha = "bearing";
  double hfov_deg = 58.0;
  reward::MonitorParams p;
  node::add_node_flags(app, flags);
  app.add_option("--csv", csv, "append every finished episode to this CSV file");
  app.add_option("--A", p.reward.A, "Eq. 1: reward at the ideal distance straight ahead")->capture_default_str();
  app.add_option("--B", p.reward.B, "Eq. 1: weight of the squared distance error")->capture_default_str();
  app.add_option("--C", p.reward.C, "Eq. 1: weight of |alpha|")->capture_default_str();
  app.add_option("--d", p.reward.d, "Eq. 1: ideal following distance, m")->capture_default_str();
  app.add_option("--alpha", alpha, "bearing (person's bearing in the robot frame) | heading (yaw difference)")
      ->capture_default_str();
  app.add_option("--lost-distance", p.termination.lost_distance, "person farther than this (m) is lost")
      ->capture_default_str();
  app.add_option("--hfov-deg", hfov_deg, "camera horizontal field of view, degrees (from the URDF)")
      ->capture_default_str();
  app.add_option("--lost-steps", p.termination.lost_steps_limit, "consecutive lost steps that fail an episode")
      ->capture_default_str();
  app.add_option("--max-steps", p.termination.max_steps, "steps of a successful episode")->capture_default_str();
  app.add_flag("!--no-collision-failure", p.termination.fail_on_collision, "collisions do not end episodes");
  CLI11_PARSE(app, argc, argv);

  return node::run_node(flags, false, [&](dds::Participant& participant) {
    p.reward.alpha = reward::parse_alpha_mode(alpha);
    p.termination.camera_hfov = hfov_deg * M_PI / 180.0;
    reward::validate(p.termination);
    for (double v : {p.reward.A, p.reward.B, p.reward.C, p.reward.d})
      if (!std::isfinite(v)) throw std::invalid_argument("reward parameters must be finite numbers");
    reward::RewardMonitorNode monitor(participant, p, csv);
    return monitor.spin();
  });
}
