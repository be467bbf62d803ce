#pragma once
// One environment in one process, without middleware: the scenario's person, the
// robot's physics and its camera, stepped together. The DDS node and the in-process
// benchmarks and tools are built on it.
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "actor_driver/script_player.hpp"
#include "follow_scenario/scenario.hpp"
#include "sim_bridge/physics.hpp"
#include "sim_bridge/renderer.hpp"
#include "sim_bridge/robot_model.hpp"

namespace follow::sim {

struct SimStep {
  double time = 0.0;  ///< s since the episode's reset
  BasePose robot;
  actor::PersonState person;
  std::vector<ContactEvent> contacts;
  double linear = 0.0, angular = 0.0;  ///< achieved over the step
};

class EpisodeSim {
 public:
  /// With the OSMesa camera the robot model describes, at `render`'s size.
  EpisodeSim(const scenario::Scenario& scenario, const RobotModel& robot, const RenderOptions& render);
  /// With a camera of the caller's making (another renderer, or one shared by tools).
  EpisodeSim(const scenario::Scenario& scenario, const RobotModel& robot, std::unique_ptr<Renderer> renderer);
  /// The same without a camera (render() throws std::logic_error): for checks on ground truth.
  EpisodeSim(const scenario::Scenario& scenario, const RobotModel& robot);
  /// Resets to `episode` of a run seeded with `seed`: the person's variation, the robot's
  /// start behind it on its path, the episode's appearance, the base's speed scale and the
  /// action duration (when the scenario draws them). Returns the initial state.
  const SimStep& reset(std::uint64_t seed, std::uint32_t episode);
  /// One control period with the commanded twist (times the episode's speed scale); the
  /// person moves to the new time.
  const SimStep& step(double linear, double angular);
  /// The same with the person's state at the new time given from outside (the DDS node
  /// takes it from actor_driver).
  const SimStep& step(double linear, double angular, const actor::PersonState& person);
  /// Plays `scenario` from the next reset on: its world's physics and solids, its scripts.
  /// The scenario must outlive this (a ScenarioPool keeps them); the same one is a no-op.
  void set_scenario(const scenario::Scenario& scenario);
  /// Renders the camera at the current state.
  void render(std::vector<std::uint8_t>& rgb);

  const SimStep& state() const { return state_; }
  /// s an action lasts in this episode: the scenario's, or drawn per episode.
  double control_period() const { return control_period_; }
  /// Achieved over commanded base speed in this episode.
  double robot_speed_scale() const { return speed_scale_; }
  const scenario::Scenario& scenario() const { return *scenario_; }
  const RobotModel& robot() const { return robot_; }
  /// The script the current episode plays.
  const actor::ScriptPlayer& player() const { return episode_.player(); }

 private:
  const scenario::Scenario* scenario_;
  RobotModel robot_;
  std::vector<actor::ScriptPlayer> players_;
  actor::ActorEpisode episode_;
  std::unique_ptr<PhysicsWorld> physics_;
  std::unique_ptr<Renderer> renderer_;
  Appearance appearance_;
  SimStep state_;
  double control_period_;
  double speed_scale_ = 1.0;
};

/// The base's speed scale and the action duration of `episode`, seeded from
/// (seed, episode, "sim_bridge.actuation"): {scale, control period}.
std::pair<double, double> draw_actuation(const scenario::Scenario& scenario, std::uint64_t seed, std::uint32_t episode);

}  // namespace follow::sim
