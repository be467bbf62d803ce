// sim_bench: the simulator's costs on this machine, as a table and as JSON.
//   sim_bench [--frames 1000] [--steps 300] [--scenario train_base_square] [--json FILE]
// render: median time per 128x128 rgb8 frame (OSMesa, readback included);
// physics: median time per 0.5 s control step (120 Bullet substeps) in the training room;
// env step: physics + render in one process; lockstep: a command to sim_bridge until its
// frame arrives, through DDS with actor_driver in the loop (both spawned here); peak RSS.
#include <CLI/CLI.hpp>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "follow_dds/participant.hpp"
#include "follow_dds/process.hpp"
#include "follow_dds/topics.hpp"
#include "follow_msgs/msg/EpisodeControlPubSubTypes.h"
#include "follow_msgs/msg/NodeStatusPubSubTypes.h"
#include "follow_node/convert.hpp"
#include "geometry_msgs/msg/TwistPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "follow_episode/actions.hpp"
#include "follow_policies/oracle.hpp"
#include "sim_bridge/episode_sim.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

struct Stats {
  double median = 0, p90 = 0, p99 = 0;
};

Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]; };
  return {at(0.5), at(0.9), at(0.99)};
}

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

}  // namespace

int main(int argc, char** argv) {
  namespace sim = follow::sim;
  CLI::App app{"sim_bench: render, physics, environment step and lockstep costs"};
  int frames = 1000, steps = 300;
  std::string scenario_name = "train_base_square", json_path;
  app.add_option("--frames", frames, "frames to render")->capture_default_str()->check(CLI::Range(10, 1000000));
  app.add_option("--steps", steps, "control steps for physics and lockstep")->capture_default_str()->check(CLI::Range(10, 1000000));
  app.add_option("--scenario", scenario_name, "scenario")->capture_default_str();
  app.add_option("--json", json_path, "also write the JSON here");
  CLI11_PARSE(app, argc, argv);
  // Single-threaded llvmpipe: measured faster at 128x128, and leaves the other core free.
  setenv("LP_NUM_THREADS", "0", 0);
  try {
    const auto scenario = follow::scenario::load_scenario(follow::scenario::resolve_scenario(scenario_name));
    const auto robot = sim::load_robot_model(FOLLOW_DEFAULT_URDF);
    sim::EpisodeSim env(scenario, robot, sim::render_options(robot.camera));
    env.reset(scenario.seed, 0);
    std::vector<std::uint8_t> rgb;

    std::vector<double> render_ms;
    for (int i = 0; i < frames; ++i) {
      const auto t0 = Clock::now();
      env.render(rgb);
      render_ms.push_back(ms_since(t0));
    }
    std::vector<double> physics_ms, env_ms;
    for (int i = 0; i < steps; ++i) {
      const int a = follow::policies::oracle_action(env.state().robot, env.state().person.X_WH.translation());
      const auto t0 = Clock::now();
      env.step(follow::episode::kPaperActions[a].linear, follow::episode::kPaperActions[a].angular);
      physics_ms.push_back(ms_since(t0));
      env.render(rgb);
      env_ms.push_back(ms_since(t0));
      if (env.state().time > 70) env.reset(scenario.seed, static_cast<std::uint32_t>(i));
    }

    // Lockstep through DDS: sim_bridge and actor_driver as processes, this one the policy.
    const int domain = 200 + static_cast<int>(getpid() % 30);
    const std::string bin = follow::proc::executable_dir();
    follow::proc::SpawnOptions spawn;
    spawn.env = {"LP_NUM_THREADS=0"};
    const std::vector<std::string> common = {scenario_name, "--namespace", "/bench", "--domain", std::to_string(domain)};
    auto with = [&](const std::string& exe) {
      std::vector<std::string> a = {exe};
      a.insert(a.end(), common.begin(), common.end());
      return a;
    };
    follow::proc::Child sim_proc(with(bin + "/sim_bridge"), spawn);
    // colcon's isolated install puts actor_driver beside this package; else it is on PATH.
    const std::string sibling = bin + "/../../actor_driver/bin/actor_driver";
    follow::proc::Child actor_proc(with(access(sibling.c_str(), X_OK) == 0 ? sibling : "actor_driver"), spawn);
    follow::dds::ParticipantOptions o;
    o.name = "sim_bench";
    o.domain_id = domain;
    o.ros_namespace = "/bench";
    follow::dds::Participant p(o);
    auto control = p.make_writer<follow_msgs::msg::EpisodeControlPubSubType>(follow::topics::kEpisodeControl,
                                                                            follow::dds::QosPreset::kDefault);
    auto cmd = p.make_writer<geometry_msgs::msg::TwistPubSubType>(follow::topics::kCmdVel, follow::dds::QosPreset::kDefault);
    auto image = p.make_reader<sensor_msgs::msg::ImagePubSubType>(follow::topics::kCameraImage,
                                                                 follow::dds::QosPreset::kDefault, 4);
    auto status = p.make_reader<follow_msgs::msg::NodeStatusPubSubType>(follow::topics::kNodeStatus,
                                                                       follow::dds::QosPreset::kDefault, 64);
    control.wait_for_matched(2, 30s);
    cmd.wait_for_matched(1, 30s);
    image.wait_for_matched(1, 30s);
    std::this_thread::sleep_for(500ms);
    follow_msgs::msg::EpisodeControl reset;
    reset.command(follow_msgs::msg::EpisodeControl_Constants::RESET);
    reset.seed(scenario.seed);
    control.write(reset);
    // START once both nodes have handled the RESET.
    std::map<std::string, std::uint32_t> resets;
    for (auto t0 = Clock::now(); resets["sim_bridge"] < 1 || resets["actor_driver"] < 1;) {
      if (Clock::now() - t0 > 20s) throw std::runtime_error("the nodes did not acknowledge the RESET");
      follow_msgs::msg::NodeStatus st;
      while (status.take(st)) resets[st.node()] = std::max(resets[st.node()], st.resets_handled());
      status.wait_for_data(50ms);
    }
    follow_msgs::msg::EpisodeControl start = reset;
    start.command(follow_msgs::msg::EpisodeControl_Constants::START);
    control.write(start);
    sensor_msgs::msg::Image img;
    if (!image.wait_for_data(20s) || !image.take(img)) throw std::runtime_error("sim_bridge sent no first frame");
    std::vector<double> lockstep_ms;
    const auto run0 = Clock::now();
    for (int i = 0; i < steps; ++i) {
      geometry_msgs::msg::Twist tw;
      tw.angular().z(0.7);  // turning in place: the episode never ends on a wall
      tw.linear().x(0.05);
      const auto t0 = Clock::now();
      cmd.write(tw);
      while (!image.take(img)) {
        if (!image.wait_for_data(20s)) throw std::runtime_error("sim_bridge stopped answering");
      }
      lockstep_ms.push_back(ms_since(t0));
    }
    const double lockstep_rate = steps / (ms_since(run0) / 1e3);
    sim_proc.stop();
    actor_proc.stop();
    rusage self{}, children{};
    getrusage(RUSAGE_SELF, &self);
    getrusage(RUSAGE_CHILDREN, &children);

    const Stats r = stats(render_ms), ph = stats(physics_ms), e = stats(env_ms), l = stats(lockstep_ms);
    std::printf("sim_bench: %s, 128x128 rgb8, LP_NUM_THREADS=%s, Release\n", scenario_name.c_str(),
                std::getenv("LP_NUM_THREADS"));
    std::printf("%-40s %10s %10s %10s\n", "measure (ms)", "median", "p90", "p99");
    std::printf("%-40s %10.3f %10.3f %10.3f\n", "render 128x128 frame", r.median, r.p90, r.p99);
    std::printf("%-40s %10.3f %10.3f %10.3f\n", "physics, one 0.5 s step (120 substeps)", ph.median, ph.p90, ph.p99);
    std::printf("%-40s %10.3f %10.3f %10.3f\n", "env step in one process (physics+render)", e.median, e.p90, e.p99);
    std::printf("%-40s %10.3f %10.3f %10.3f\n", "lockstep step through DDS (cmd -> frame)", l.median, l.p90, l.p99);
    std::printf("lockstep steps/s through DDS: %.0f (in one process: %.0f)\n", lockstep_rate, 1e3 / e.median);
    std::printf("peak RSS: bench %.1f MiB, largest child %.1f MiB\n", self.ru_maxrss / 1024.0, children.ru_maxrss / 1024.0);
    std::ostringstream js;
    js << "{\"benchmark\":\"sim\",\"scenario\":\"" << scenario_name << "\",\"render_ms\":{\"median\":" << r.median
       << ",\"p90\":" << r.p90 << ",\"p99\":" << r.p99 << "},\"physics_step_ms\":{\"median\":" << ph.median
       << ",\"p90\":" << ph.p90 << "},\"env_step_ms\":{\"median\":" << e.median << ",\"p90\":" << e.p90
       << "},\"lockstep_step_ms\":{\"median\":" << l.median << ",\"p90\":" << l.p90 << ",\"p99\":" << l.p99
       << "},\"lockstep_steps_per_s\":" << lockstep_rate << ",\"peak_rss_mib\":{\"bench\":" << self.ru_maxrss / 1024.0
       << ",\"largest_child\":" << children.ru_maxrss / 1024.0 << "}}";
    std::printf("%s\n", js.str().c_str());
    if (!json_path.empty()) std::ofstream(json_path) << js.str() << "\n";
    return 0;
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "sim_bench: %s\n", ex.what());
    return 1;
  }
}
