#include "follow_episode/outcome.hpp"

#include <stdexcept>
#include <string>

namespace follow::episode {

const char* to_string(Status status) {
  switch (status) {
    case Status::kRunning: return "running";
    case Status::kSuccess: return "success";
    case Status::kFailure: return "failure";
  }
  return "unknown";
}

const char* to_string(Cause cause) {
  switch (cause) {
    case Cause::kNone: return "none";
    case Cause::kStepLimit: return "step_limit";
    case Cause::kPersonLost: return "person_lost";
    case Cause::kCollisionWall: return "collision_wall";
    case Cause::kCollisionObstacle: return "collision_obstacle";
    case Cause::kCollisionPerson: return "collision_person";
    case Cause::kAborted: return "aborted";
  }
  return "unknown";
}

Cause parse_cause(std::string_view text) {
  for (Cause c : {Cause::kNone, Cause::kStepLimit, Cause::kPersonLost, Cause::kCollisionWall,
                  Cause::kCollisionObstacle, Cause::kCollisionPerson, Cause::kAborted}) {
    if (text == to_string(c)) return c;
  }
  throw std::invalid_argument("'" + std::string(text) + "' is not a termination cause");
}

bool is_collision(Cause cause) {
  return cause == Cause::kCollisionWall || cause == Cause::kCollisionObstacle || cause == Cause::kCollisionPerson;
}

}  // namespace follow::episode
