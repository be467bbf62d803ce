#include "sim_bridge/episode_sim.hpp"

#include <cmath>
#include <stdexcept>
#include <tuple>

#include "follow_episode/random.hpp"

namespace follow::sim {

EpisodeSim::EpisodeSim(const scenario::Scenario& scenario, const RobotModel& robot, const RenderOptions& render)
    : EpisodeSim(scenario, robot, make_osmesa_renderer(scenario.world, render)) {}

EpisodeSim::EpisodeSim(const scenario::Scenario& scenario, const RobotModel& robot, std::unique_ptr<Renderer> renderer)
    : EpisodeSim(scenario, robot) {
  renderer_ = std::move(renderer);
}

EpisodeSim::EpisodeSim(const scenario::Scenario& scenario, const RobotModel& robot)
    : scenario_(&scenario),
      robot_(robot),
      players_(actor::script_players(scenario)),
      episode_(players_.front()),
      physics_(std::make_unique<PhysicsWorld>(scenario.world, robot)),
      appearance_(default_appearance(scenario.world, scenario)),
      control_period_(scenario.control_period) {}

std::pair<double, double> draw_actuation(const scenario::Scenario& s, std::uint64_t seed, std::uint32_t episode) {
  auto rng = episode::component_rng(seed, episode, "sim_bridge.actuation");
  const auto& r = s.randomize;
  const double scale = episode::uniform(rng, r.robot_speed_scale.lo, r.robot_speed_scale.hi);
  const double period = r.control_period ? episode::uniform(rng, r.control_period->lo, r.control_period->hi)
                                         : s.control_period;
  return {scale, period};
}

void EpisodeSim::set_scenario(const scenario::Scenario& scenario) {
  if (&scenario == scenario_) return;
  auto players = actor::script_players(scenario);
  auto physics = std::make_unique<PhysicsWorld>(scenario.world, robot_);
  // Nothing has changed yet if either threw.
  players_ = std::move(players);
  episode_ = actor::ActorEpisode(players_.front());
  physics_ = std::move(physics);
  if (renderer_) renderer_->set_world(scenario.world);
  scenario_ = &scenario;
  appearance_ = default_appearance(scenario.world, scenario);
  control_period_ = scenario.control_period;
}

const SimStep& EpisodeSim::reset(std::uint64_t seed, std::uint32_t episode) {
  const auto variation = actor::draw_variation(scenario_->randomize, seed, episode, players_.size());
  episode_.reset(players_.at(variation.script), 0.0, variation);
  appearance_ = draw_appearance(scenario_->world, *scenario_, seed, episode);
  std::tie(speed_scale_, control_period_) = draw_actuation(*scenario_, seed, episode);
  const Eigen::Isometry3d X_WR = actor::robot_start(episode_.player(), episode_, scenario_->robot_start, 0.0);
  const Eigen::Vector3d f = X_WR.linear().col(0);
  state_ = SimStep{};
  state_.robot = {X_WR.translation().x(), X_WR.translation().y(), std::atan2(f.y(), f.x())};
  state_.person = episode_.state_at(0.0);
  physics_->reset(state_.robot, state_.person.X_WH.translation().head<2>());
  return state_;
}

const SimStep& EpisodeSim::step(double linear, double angular) {
  return step(linear, angular, episode_.state_at(state_.time + control_period_));
}

const SimStep& EpisodeSim::step(double linear, double angular, const actor::PersonState& person) {
  const double t = state_.time + control_period_;
  state_.person = person;
  physics_->set_person(state_.person.X_WH.translation().head<2>());
  const StepResult r = physics_->step(speed_scale_ * linear, speed_scale_ * angular, control_period_);
  state_.time = t;
  state_.robot = r.pose;
  state_.contacts = r.contacts;
  state_.linear = r.linear;
  state_.angular = r.angular;
  return state_;
}

void EpisodeSim::render(std::vector<std::uint8_t>& rgb) {
  if (!renderer_) throw std::logic_error("this EpisodeSim was made without a camera");
  FrameState f;
  f.X_WC = isometry(state_.robot) * robot_.camera.X_BC;
  f.X_WH = state_.person.X_WH;
  f.walk_phase = state_.person.walk_phase;
  f.appearance = appearance_;
  renderer_->render(f, rgb);
}

}  // namespace follow::sim
