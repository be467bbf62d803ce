// sim_bridge: the command line of the simulator node (sim_bridge_node.hpp).
#include <CLI/CLI.hpp>

#include <cstdint>
#include <cstdio>

#include "follow_node/node_main.hpp"
#include "follow_scenario/pool.hpp"
#include "follow_scenario/scenario.hpp"
#include "sim_bridge/robot_model.hpp"
#include "sim_bridge_node.hpp"

int main(int argc, char** argv) {
  namespace dds = follow::dds;
  namespace sim = follow::sim;
  CLI::App app{"sim_bridge: the TIAGo base in Bullet and its head camera through OSMesa, over DDS"};
  std::string scenario_name, pool_file, urdf = FOLLOW_DEFAULT_URDF;
  follow::node::NodeFlags flags{"sim_bridge", {}, {}, "default", {}};
  int width = 0, height = 0;
  sim::NodeOptions options;
  app.add_option("scenario", scenario_name, "scenario name or YAML file")->required();
  app.add_option("--pool", pool_file,
                 "file listing more scenario files (one a line): a RESET that names one of them plays it")
      ->check(CLI::ExistingFile);
  follow::node::add_node_flags(app, flags);
  app.add_option("--urdf", urdf, "robot description")->capture_default_str();
  app.add_option("--width", width, "camera image width (default: the URDF's)")->check(CLI::Range(1, 640));
  app.add_option("--height", height, "camera image height (default: the URDF's)")->check(CLI::Range(1, 480));
  app.add_option("--realtime", options.realtime_factor, "step on a timer at this real-time factor (0: lockstep)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--person-timeout", options.person_timeout, "s before reporting a missing person pose")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  std::string encoding = "rgb8";
  app.add_option("--encoding", encoding, "camera image encoding")->capture_default_str()->check(
      CLI::IsMember({"rgb8", "bgr8"}));
  app.add_flag("--global-clock", options.global_clock,
               "also publish the clock on /clock, for rviz2 and other ROS 2 tools with use_sim_time");
  app.add_flag("--lossless-frames", options.lossless_frames,
               "keep each camera frame until every reliable reader has it (lockstep only): a reader that falls "
               "behind, such as a bag recorder, slows the simulation instead of missing frames");
  std::int64_t clock_start = 0;
  app.add_option("--clock-start", clock_start,
                 "s on the clock of the first episode (a restarted sim_bridge starts past its predecessor's)")
      ->capture_default_str()
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{2000000000}));
  CLI11_PARSE(app, argc, argv);
  if (options.lossless_frames && options.realtime_factor > 0) {
    std::fprintf(stderr, "sim_bridge: --lossless-frames is for lockstep runs; with --realtime the clock does not wait "
                         "for a reader\n");
    return 2;
  }
  options.clock_start_ns = clock_start * 1000000000LL;
  options.bgr = encoding == "bgr8";
  return follow::node::run_node(flags, false, [&](dds::Participant& p) {
    namespace sc = follow::scenario;
    sc::ScenarioPool pool(sc::load_scenario(sc::resolve_scenario(scenario_name)), pool_file);
    const auto robot = sim::load_robot_model(urdf);
    const auto render = sim::render_options(robot.camera, width, height);
    sim::EpisodeSim env(pool.front(), robot, render);
    return sim::run_sim_bridge(p, env, pool, render, options);
  });
}
