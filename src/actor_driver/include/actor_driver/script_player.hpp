#pragma once
// Plays a Gazebo actor <script>: trajectories one after the other in id order, each a
// spline through its waypoints (Gazebo's semantics: tension 0 is Catmull-Rom, 1 straight
// segments that ease in and out of each waypoint; orientation slerped), looping or
// holding the last pose. The walk cycle advances with the distance walked, as Gazebo's
// interpolate_x does. ScriptPlayer is immutable; ActorEpisode is one episode's timing.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "follow_scenario/scenario.hpp"
#include "follow_scenario/world.hpp"

namespace follow::actor {

struct PersonState {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  ///< person (feet) in the world
  double walk_phase = 0.0;  ///< [0, 1)
  double distance = 0.0;    ///< m walked since the script's time 0
  double speed = 0.0;       ///< m/s of simulated time
  double script_time = 0.0; ///< s into the script (unwrapped)
  bool walking = false;
};

class ScriptPlayer {
 public:
  /// Throws std::invalid_argument for an empty script or a non-positive stride.
  ScriptPlayer(scenario::ActorScript script, double stride_length);

  /// The person at `script_time` s into the script (wrapped when it loops, held at the
  /// end when it does not). Pure: the same time always gives the same state.
  PersonState at(double script_time) const;

  double duration() const { return duration_; }
  /// Length of one pass of the script in the ground plane, m.
  double length() const { return length_; }
  const scenario::ActorScript& script() const { return script_; }

 private:
  struct Segment {
    double t0, t1;                       // script times of its ends
    Eigen::Vector3d p0, p1, m0, m1;      // Hermite ends and tangents
    Eigen::Quaterniond q0, q1;
    std::vector<double> arc;             // cumulative ground length at kArcSamples + 1 points
    double s0 = 0.0;                     // distance walked at its start within one pass
  };
  static constexpr int kArcSamples = 32;
  Eigen::Vector3d position(const Segment& s, double u) const;
  double distance_in_pass(double t) const;
  const Segment& segment_at(double t) const;

  scenario::ActorScript script_;
  double stride_;
  std::vector<Segment> segments_;
  double duration_ = 0.0;
  double length_ = 0.0;
};

/// What varies per episode (drawn from the scenario's randomisation, seeded).
struct EpisodeVariation {
  double speed_scale = 1.0;   ///< script time runs this much faster than simulated time
  double start_phase = 0.0;   ///< fraction of the script the episode starts at
  std::size_t script = 0;     ///< which of the scenario's scripts the episode plays
};

/// The variation of `episode`, from the scenario's ranges and the run seed.
/// With `scripts` > 1 the episode's script is drawn too, uniformly.
EpisodeVariation draw_variation(const scenario::Randomization& r, std::uint64_t seed, std::uint32_t episode,
                                std::size_t scripts = 1);

/// One player for each of the scenario's scripts, in order.
std::vector<ScriptPlayer> script_players(const scenario::Scenario& s);

/// One episode of the script in simulated time.
class ActorEpisode {
 public:
  explicit ActorEpisode(const ScriptPlayer& player) : player_(&player) {}
  /// A new episode whose clock reads `t_reset` (s): auto_start scripts start then.
  void reset(double t_reset, const EpisodeVariation& variation);
  /// The same, playing `player` from now on (the episode's drawn script).
  void reset(const ScriptPlayer& player, double t_reset, const EpisodeVariation& variation) {
    player_ = &player;
    reset(t_reset, variation);
  }
  const ScriptPlayer& player() const { return *player_; }
  /// The start command: starts an auto_start=false script (no effect otherwise).
  void start(double t);
  /// The person at simulated time `t` (s).
  PersonState state_at(double t) const;
  /// Script time the episode begins at.
  double start_script_time() const { return tau0_; }

 private:
  const ScriptPlayer* player_;
  EpisodeVariation variation_;
  double tau0_ = 0.0;
  double t_start_ = 0.0;
  bool started_ = false;
};

/// Where the robot starts for an episode: `behind` metres back along the person's path
/// from where the episode begins, facing the person.
Eigen::Isometry3d robot_start(const ScriptPlayer& player, const ActorEpisode& episode,
                              const scenario::RobotStart& start, double t_reset);

}  // namespace follow::actor
