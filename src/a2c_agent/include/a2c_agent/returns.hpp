#pragma once
// The arithmetic of A2C that needs no tensors: n-step discounted returns bootstrapped from
// the critic, and advantages (Eq. 3 of the paper). Rollouts are T steps x N environments,
// stored time-major (index t * N + n).
#include <cstddef>
#include <vector>

namespace follow::a2c {

/// R_t = r_t + gamma * (1 - done_t) * R_{t+1}, with R_T = bootstrap (the critic's value of
/// the state after the last step). done_t: the episode ended with step t (its reward r_t
/// is the last), so nothing is bootstrapped across it.
std::vector<float> n_step_returns(const std::vector<float>& rewards, const std::vector<float>& dones,
                                  const std::vector<float>& bootstrap, float gamma, std::size_t steps,
                                  std::size_t envs);

/// What the learner is trained on for one step (the reported reward stays Eq. 1's):
/// the Eq. 1 reward raised to at least `floor`, less `collision_penalty` on the last step of
/// an episode a collision ended, times `scale`. With Eq. 1 alone a collision can be the best
/// way out of a bad episode, since a robot far from the person earns down to -35 a step and
/// a wall ends the episode at once: with a floor F < 0 the ten steps before the person
/// counts as lost cost at most 10 F, so any penalty above that makes driving into a wall
/// worse than trying to catch up. floor = -infinity and penalty 0 are the paper's setting.
float learning_reward(double eq1, bool collided, double floor, double collision_penalty, double scale);

/// A_t = R_t - V(s_t).
std::vector<float> advantages(const std::vector<float>& returns, const std::vector<float>& values);

}  // namespace follow::a2c
