#pragma once
// A policy file stepped live, one frame at a time, with its LSTM state carried from step
// to step (the state a lockstep episode carries) until reset(). Greedy: the arg max of
// the actor's logits, as `orchestrator eval` runs a policy. The torch headers stay in the
// source file.
#include <array>
#include <memory>
#include <string>

#include "follow_episode/frame.hpp"

namespace follow::deploy {

class PolicyRunner {
 public:
  /// Loads `file` (a policy file a2c_agent wrote); throws std::runtime_error with one line
  /// naming the file when it is not one. `threads`: LibTorch's intra-op threads.
  explicit PolicyRunner(const std::string& file, int threads = 1);
  ~PolicyRunner();
  PolicyRunner(const PolicyRunner&) = delete;
  PolicyRunner& operator=(const PolicyRunner&) = delete;

  /// The action (0 forward, 1 left, 2 right) for `frame`, which must be the network's
  /// width x height rgb8; the LSTM state moves on (with this action, for a network that
  /// takes the previous one: the action chosen, whatever a safety layer makes of it).
  int act(const episode::Frame& frame);
  /// The actor's logits of the last act().
  const std::array<float, 3>& logits() const { return logits_; }
  /// The LSTM state back to the episode start's.
  void reset();
  int width() const;
  int height() const;
  /// "conv 4 x 3x3/2 x 32, LSTM 256, 3 actions: ... parameters".
  std::string describe() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::array<float, 3> logits_{};
};

}  // namespace follow::deploy
