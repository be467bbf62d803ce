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

/// A_t = R_t - V(s_t).
std::vector<float> advantages(const std::vector<float>& returns, const std::vector<float>& values);

}  // namespace follow::a2c
