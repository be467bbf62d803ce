#pragma once
// The paper's discrete actions (its Table 1): what a policy chooses, what the base is sent.

namespace follow::episode {

/// A base command: m/s forward, rad/s about +z (positive turns left).
struct Action {
  double linear = 0.0;
  double angular = 0.0;
};

/// Forward, rotate left, rotate right: the index a policy outputs.
inline constexpr Action kPaperActions[3] = {{0.8, 0.0}, {0.05, 0.7}, {0.05, -0.7}};
inline constexpr int kActionCount = 3;

}  // namespace follow::episode
