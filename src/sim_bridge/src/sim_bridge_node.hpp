#pragma once
// sim_bridge's node: one environment's simulator over DDS (sim_bridge_node.cpp); main.cpp
// is its command line.
#include <cstdint>

#include "follow_dds/participant.hpp"
#include "follow_scenario/pool.hpp"
#include "sim_bridge/episode_sim.hpp"

namespace follow::sim {

struct NodeOptions {
  double realtime_factor = 0.0;  ///< 0: lockstep
  double person_timeout = 10.0;  ///< s to wait for the person's pose of a step
  std::int64_t clock_start_ns = 0;  ///< the clock of the first episode
  bool bgr = false;  ///< publish bgr8 (as many real cameras do) instead of rgb8
  /// Also publish the clock on the global /clock, for ROS 2 tools with use_sim_time
  /// (rviz2) watching one environment.
  bool global_clock = false;
  /// Keep each camera frame until every reliable reader has acknowledged it (lockstep
  /// only): a reader that falls behind, such as a bag recorder on a loaded machine, slows
  /// the simulation instead of missing frames.
  bool lossless_frames = false;
};

/// Serves the environment until shutdown is requested; 0 when it stopped cleanly. A RESET
/// that names a scenario of `pool` other than the one playing switches `env` to it.
int run_sim_bridge(dds::Participant& participant, EpisodeSim& env, scenario::ScenarioPool& pool,
                   const RenderOptions& render, const NodeOptions& options);

}  // namespace follow::sim
