#include "a2c_agent/returns.hpp"

#include <algorithm>

#include <stdexcept>
#include <string>

namespace follow::a2c {

std::vector<float> n_step_returns(const std::vector<float>& rewards, const std::vector<float>& dones,
                                  const std::vector<float>& bootstrap, float gamma, std::size_t steps,
                                  std::size_t envs) {
  if (rewards.size() != steps * envs || dones.size() != steps * envs || bootstrap.size() != envs)
    throw std::invalid_argument("n_step_returns: rewards and dones need " + std::to_string(steps) + " x " +
                                std::to_string(envs) + " values and bootstrap " + std::to_string(envs));
  std::vector<float> out(steps * envs);
  std::vector<float> next = bootstrap;
  for (std::size_t t = steps; t-- > 0;)
    for (std::size_t n = 0; n < envs; ++n) {
      const std::size_t i = t * envs + n;
      next[n] = rewards[i] + gamma * (1.0f - dones[i]) * next[n];
      out[i] = next[n];
    }
  return out;
}

std::vector<float> advantages(const std::vector<float>& returns, const std::vector<float>& values) {
  if (returns.size() != values.size()) throw std::invalid_argument("advantages: returns and values differ in size");
  std::vector<float> out(returns.size());
  for (std::size_t i = 0; i < returns.size(); ++i) out[i] = returns[i] - values[i];
  return out;
}

float learning_reward(double eq1, bool collided, double floor, double collision_penalty, double scale) {
  const double r = std::max(eq1, floor) - (collided ? collision_penalty : 0.0);
  return static_cast<float>(r * scale);
}

}  // namespace follow::a2c
