#pragma once
// The head camera. A renderer draws the world (floor, walls, obstacles in their colours
// and light) and the person as an articulated figure about 1.7 m tall whose legs and arms
// swing with the walk phase, from the camera's optical frame, into rgb8. Backends hide
// behind render() (which validates) over do_render(), and are made by a factory.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "follow_scenario/scenario.hpp"
#include "follow_scenario/world.hpp"
#include "sim_bridge/robot_model.hpp"

namespace follow::sim {

/// What the test protocol varies per episode: lighting and colours.
struct Appearance {
  double light_scale = 1.0;                       ///< multiplies the world's light
  Eigen::Vector3d light_direction{-0.5, 0.1, -0.9};  ///< world frame
  scenario::Colour wall_tint{1, 1, 1, 1};         ///< multiplies wall colours
  scenario::Colour floor_tint{1, 1, 1, 1};
  scenario::Colour shirt{0.80, 0.15, 0.12, 1};
  scenario::Colour trousers{0.15, 0.18, 0.35, 1};
  scenario::Colour skin{0.85, 0.65, 0.52, 1};
  double person_height = 1.72;  ///< m from the feet to the top of the head
  /// Empty: every solid in the world's colour. Otherwise one colour per solid of the
  /// world, in its order (obstacles drawn anew, walls and floor as the world has them).
  std::vector<scenario::Colour> solid_colours;
};

/// The world's own appearance (its first directional light: its direction, and its
/// diffuse brightness over the built-in sun's 0.8 as the light scale), unvaried.
Appearance default_appearance(const scenario::World& world);
/// The same with the scenario's person (height, and clothes where it names them).
Appearance default_appearance(const scenario::World& world, const scenario::Scenario& scenario);

/// The appearance of `episode`: the world's, varied by the scenario's ranges, seeded
/// from (seed, episode, "sim_bridge.appearance").
Appearance draw_appearance(const scenario::World& world, const scenario::Randomization& r, std::uint64_t seed,
                           std::uint32_t episode);
/// The same from the scenario's own appearance (default_appearance with its person).
Appearance draw_appearance(const scenario::World& world, const scenario::Scenario& scenario, std::uint64_t seed,
                           std::uint32_t episode);

struct FrameState {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();  ///< optical frame: z forward, x right, y down
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  ///< person's feet, x forward
  double walk_phase = 0.0;
  bool person_visible = true;
  Appearance appearance;
};

struct RenderOptions {
  int width = 128;
  int height = 128;
  double horizontal_fov = 1.0123;
  double near_clip = 0.05;
  double far_clip = 20.0;
};

/// Options from the URDF camera, with the image size overridden when given (> 0).
RenderOptions render_options(const CameraModel& camera, int width = 0, int height = 0);

class Renderer {
 public:
  virtual ~Renderer() = default;
  /// Renders into `rgb` (resized to width * height * 3, top row first). Throws
  /// std::invalid_argument for a non-finite pose.
  void render(const FrameState& state, std::vector<std::uint8_t>& rgb);
  const RenderOptions& options() const { return options_; }
  /// Triangles drawn for the person (a budget the renderer keeps small).
  virtual int person_triangles() const = 0;
  /// Draws `world`'s solids from now on (a new episode in another world).
  virtual void set_world(const scenario::World& world) = 0;

 protected:
  explicit Renderer(const RenderOptions& options) : options_(options) {}
  virtual void do_render(const FrameState& state, std::uint8_t* rgb) = 0;
  RenderOptions options_;
};

/// Offscreen software rendering through OSMesa (no display, no GPU). Sizes up to
/// 640 x 480; throws std::invalid_argument beyond, std::runtime_error if OSMesa fails.
std::unique_ptr<Renderer> make_osmesa_renderer(const scenario::World& world, const RenderOptions& options);

}  // namespace follow::sim
