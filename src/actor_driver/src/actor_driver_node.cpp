// actor_driver: plays the scenario's actor script against the simulation clock it
// receives, publishing the person's pose and gait for every step of every episode.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "actor_driver/script_player.hpp"
#include "follow_dds/participant.hpp"
#include "follow_episode/reset_gate.hpp"
#include "follow_dds/topics.hpp"
#include "follow_dds/waiter.hpp"
#include "follow_msgs/msg/EpisodeControlPubSubTypes.h"
#include "follow_msgs/msg/PersonGaitPubSubTypes.h"
#include "follow_node/convert.hpp"
#include "follow_node/node_main.hpp"
#include "follow_node/shutdown.hpp"
#include "follow_node/status.hpp"
#include "follow_scenario/pool.hpp"
#include "follow_scenario/scenario.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "rosgraph_msgs/msg/ClockPubSubTypes.h"

namespace follow::actor {
namespace {

using dds::QosPreset;
namespace control = follow_msgs::msg::EpisodeControl_Constants;

class ActorDriverNode {
 public:
  ActorDriverNode(dds::Participant& p, scenario::ScenarioPool& pool)
      : pool_(pool),
        scenario_(&pool.front()),
        players_(script_players(pool.front())),
        episode_(players_.front()),
        // The lockstep clock is read reliably: a lost tick would stall the graph.
        clock_(p.make_reader<rosgraph_msgs::msg::ClockPubSubType>(topics::kClock, QosPreset::kDefault, 16)),
        control_(p.make_reader<follow_msgs::msg::EpisodeControlPubSubType>(topics::kEpisodeControl,
                                                                          QosPreset::kDefault)),
        pose_(p.make_writer<geometry_msgs::msg::PoseStampedPubSubType>(topics::kPersonPose, QosPreset::kDefault, 16)),
        gait_(p.make_writer<follow_msgs::msg::PersonGaitPubSubType>(topics::kPersonGait, QosPreset::kDefault, 16)),
        status_(p, "actor_driver") {
    waiter_.add(clock_);
    waiter_.add(control_);
    episode_.reset(0.0, {});
  }

  int spin() {
    using namespace std::chrono_literals;
    while (!node::shutdown_requested()) {
      waiter_.wait(100ms);
      follow_msgs::msg::EpisodeControl c;
      while (control_.take(c)) on_control(c);
      rosgraph_msgs::msg::Clock tick;
      while (clock_.take(tick)) on_clock(node::to_ns(tick.clock()));
      status_.report(node::NodeState::kRunning, {episode_index_, attempt_, steps_, gate_.handled(), rejected_,
                                                 clock_.matched() > 0 && control_.matched() > 0},
                     problem_);
    }
    status_.report(node::NodeState::kStopping, {episode_index_, attempt_, steps_, gate_.handled(), rejected_}, "shutdown", true);
    return 0;
  }

 private:
  void on_control(const follow_msgs::msg::EpisodeControl& c) {
    if (c.command() == control::RESET) {
      if (!switch_scenario(c.scenario())) return;  // not handled: it is said again
      if (!gate_.accept({c.episode(), c.attempt()})) return;  // a repeat
      episode_index_ = c.episode();
      attempt_ = c.attempt();
      variation_ = draw_variation(scenario_->randomize, c.seed(), c.episode(), players_.size());
      reset_pending_ = true;  // the episode's clock origin is its next tick
      steps_ = 0;
    } else if (c.command() == control::START) {
      start_pending_ = true;
    } else if (c.command() != control::STOP) {
      ++rejected_;
      std::fprintf(stderr, "actor_driver: rejected episode control with unknown command %u\n", c.command());
    }
  }

  // The episode's scenario, named by its RESET ("" or the one playing: no change).
  bool switch_scenario(const std::string& name) {
    if (name.empty() || name == scenario_->name) return true;
    try {
      const scenario::Scenario& next = pool_.get(name);
      players_ = script_players(next);
      episode_ = ActorEpisode(players_.front());
      scenario_ = &next;
      return true;
    } catch (const std::exception& e) {
      ++rejected_;
      const std::string why = e.what();
      if (why != problem_) std::fprintf(stderr, "actor_driver: rejected a RESET: %s\n", why.c_str());
      problem_ = why;
      return false;
    }
  }

  void on_clock(std::int64_t ns) {
    if (ns < 0) {
      ++rejected_;
      return;
    }
    if (reset_pending_) {
      // Time within the episode, from integer nanoseconds: an episode plays the same
      // whatever the absolute clock (which runs on across episodes) says.
      origin_ns_ = ns;
      episode_.reset(players_.at(variation_.script), 0.0, variation_);
      reset_pending_ = false;
    }
    if (ns < origin_ns_) {  // a late tick from before this episode
      ++rejected_;
      return;
    }
    const double t = static_cast<double>(ns - origin_ns_) * 1e-9;
    if (start_pending_) {
      episode_.start(t);
      start_pending_ = false;
    }
    const PersonState st = episode_.state_at(t);
    geometry_msgs::msg::PoseStamped pose;
    pose.header().stamp(node::to_time(ns));
    pose.header().frame_id("world");
    const Eigen::Vector3d p = st.X_WH.translation();
    pose.pose().position().x(p.x());
    pose.pose().position().y(p.y());
    pose.pose().position().z(p.z());
    const Eigen::Quaterniond q(st.X_WH.linear());
    pose.pose().orientation().x(q.x());
    pose.pose().orientation().y(q.y());
    pose.pose().orientation().z(q.z());
    pose.pose().orientation().w(q.w());
    pose_.write(pose);
    follow_msgs::msg::PersonGait gait;
    gait.header() = pose.header();
    gait.phase(st.walk_phase);
    gait.distance(st.distance);
    gait.speed(st.speed);
    gait.walking(st.walking);
    gait_.write(gait);
    ++steps_;
  }

  scenario::ScenarioPool& pool_;
  const scenario::Scenario* scenario_;
  std::vector<ScriptPlayer> players_;
  std::string problem_;
  ActorEpisode episode_;
  EpisodeVariation variation_;
  bool reset_pending_ = false;
  bool start_pending_ = false;
  std::uint32_t episode_index_ = 0;
  std::int64_t origin_ns_ = 0;
  std::uint32_t attempt_ = 0;
  std::uint32_t steps_ = 0;
  episode::ResetGate gate_;
  std::uint64_t rejected_ = 0;

  dds::Reader<rosgraph_msgs::msg::ClockPubSubType> clock_;
  dds::Reader<follow_msgs::msg::EpisodeControlPubSubType> control_;
  dds::Writer<geometry_msgs::msg::PoseStampedPubSubType> pose_;
  dds::Writer<follow_msgs::msg::PersonGaitPubSubType> gait_;
  node::StatusReporter status_;
  dds::Waiter waiter_;
};

}  // namespace
}  // namespace follow::actor

int main(int argc, char** argv) {
  namespace dds = follow::dds;
  CLI::App app{"actor_driver: the walking person of a scenario, driven by the simulation clock"};
  std::string scenario_name, pool_file;
  follow::node::NodeFlags flags{"actor_driver", {}, {}, "default", {}};
  app.add_option("scenario", scenario_name, "scenario name or YAML file")->required();
  app.add_option("--pool", pool_file,
                 "file listing more scenario files (one a line): a RESET that names one of them plays it")
      ->check(CLI::ExistingFile);
  follow::node::add_node_flags(app, flags);
  CLI11_PARSE(app, argc, argv);
  return follow::node::run_node(flags, false, [&](dds::Participant& p) {
    namespace sc = follow::scenario;
    sc::ScenarioPool pool(sc::load_scenario(sc::resolve_scenario(scenario_name)), pool_file);
    follow::actor::ActorDriverNode node(p, pool);
    return node.spin();
  });
}
