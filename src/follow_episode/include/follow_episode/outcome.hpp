#pragma once
// How a step of an episode stands, and why an episode ended: the values of
// follow_msgs/StepReward's STATUS_ and CAUSE_ constants, named.
#include <cstdint>
#include <string_view>

namespace follow::episode {

enum class Status : std::uint8_t { kRunning = 0, kSuccess = 1, kFailure = 2 };

/// Values equal follow_msgs/StepReward's CAUSE_ constants.
enum class Cause : std::uint8_t {
  kNone = 0,
  kStepLimit = 1,
  kPersonLost = 2,
  kCollisionWall = 3,
  kCollisionObstacle = 4,
  kCollisionPerson = 5,
  kAborted = 6,
};

const char* to_string(Status status);
const char* to_string(Cause cause);
/// Parses to_string(Cause) back; throws std::invalid_argument naming the text.
Cause parse_cause(std::string_view text);
/// Ended by the robot touching a wall, an obstacle or the person.
bool is_collision(Cause cause);

}  // namespace follow::episode
