#include "sim_bridge/renderer.hpp"

#include <cmath>
#include <stdexcept>

#include "follow_episode/random.hpp"

namespace follow::sim {

Appearance default_appearance(const scenario::World& world) {
  Appearance a;
  for (const auto& l : world.lights) {
    if (!l.directional) continue;
    if (l.direction.norm() > 1e-9) a.light_direction = l.direction.normalized();
    // To a millionth, so the built-in sun's 0.8 gives exactly 1 (frames stay bit for bit).
    a.light_scale = std::round((l.diffuse.r + l.diffuse.g + l.diffuse.b) / (3 * 0.8) * 1e6) / 1e6;
    break;
  }
  return a;
}

Appearance default_appearance(const scenario::World& world, const scenario::Scenario& scenario) {
  Appearance a = default_appearance(world);
  a.person_height = scenario.person_height;
  if (scenario.shirt) a.shirt = *scenario.shirt;
  if (scenario.trousers) a.trousers = *scenario.trousers;
  return a;
}

namespace {
Appearance vary(Appearance a, const scenario::World& world, const scenario::Randomization& r, std::uint64_t seed,
                std::uint32_t episode) {
  auto rng = episode::component_rng(seed, episode, "sim_bridge.appearance");
  a.light_scale *= episode::uniform(rng, r.light_intensity.lo, r.light_intensity.hi);
  const double yaw = episode::uniform(rng, -r.light_direction_jitter, r.light_direction_jitter);
  const double tilt = episode::uniform(rng, -r.light_direction_jitter, r.light_direction_jitter);
  a.light_direction = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()) * a.light_direction)
                          .normalized();
  auto tint = [&](double jitter) {
    return scenario::Colour{1 + episode::uniform(rng, -jitter, jitter), 1 + episode::uniform(rng, -jitter, jitter),
                            1 + episode::uniform(rng, -jitter, jitter), 1};
  };
  a.wall_tint = tint(r.wall_colour_jitter);
  a.floor_tint = tint(r.floor_colour_jitter);
  if (r.clothing_colours) {
    auto colour = [&]() {
      return scenario::Colour{episode::uniform(rng, 0.05, 0.95), episode::uniform(rng, 0.05, 0.95),
                              episode::uniform(rng, 0.05, 0.95), 1};
    };
    a.shirt = colour();
    a.trousers = colour();
  }
  if (r.obstacle_colours) {  // drawn last: the draws above stay those of scenarios without it
    for (const auto& s : world.solids)
      a.solid_colours.push_back(s.role != scenario::SolidRole::kObstacle
                                    ? s.colour
                                    : scenario::Colour{episode::uniform(rng, 0.05, 0.95), episode::uniform(rng, 0.05, 0.95),
                                                       episode::uniform(rng, 0.05, 0.95), 1});
  }
  return a;
}
}  // namespace

Appearance draw_appearance(const scenario::World& world, const scenario::Randomization& r, std::uint64_t seed,
                           std::uint32_t episode) {
  return vary(default_appearance(world), world, r, seed, episode);
}

Appearance draw_appearance(const scenario::World& world, const scenario::Scenario& scenario, std::uint64_t seed,
                           std::uint32_t episode) {
  return vary(default_appearance(world, scenario), world, scenario.randomize, seed, episode);
}

RenderOptions render_options(const CameraModel& camera, int width, int height) {
  RenderOptions o;
  o.width = width > 0 ? width : camera.width;
  o.height = height > 0 ? height : camera.height;
  o.horizontal_fov = camera.horizontal_fov;
  o.near_clip = camera.near_clip;
  o.far_clip = camera.far_clip;
  return o;
}

void Renderer::render(const FrameState& state, std::vector<std::uint8_t>& rgb) {
  if (!state.X_WC.matrix().allFinite() || !state.X_WH.matrix().allFinite() || !std::isfinite(state.walk_phase))
    throw std::invalid_argument("cannot render a frame with a non-finite camera or person pose");
  rgb.resize(static_cast<std::size_t>(options_.width) * options_.height * 3);
  do_render(state, rgb.data());
}

}  // namespace follow::sim
