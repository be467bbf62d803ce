#pragma once
// Synchronous batched A2C (the paper's Eq. 2 and 3): rollouts of T steps over N
// environments, n-step returns bootstrapped from the critic, advantage = return - value,
// policy-gradient loss with an entropy bonus, value loss, Adam, gradient-norm clipping,
// truncated back-propagation through the rollout with the LSTM state reset where an
// episode starts. Every number configurable; Table 3's values are the defaults.
#include <torch/torch.h>

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "a2c_agent/bf16.hpp"
#include "a2c_agent/config.hpp"
#include "a2c_agent/model.hpp"

namespace follow::a2c {


/// The probability that the teacher drives a step after `env_steps` environment steps.
double teacher_drive_probability(const A2CConfig& config, std::uint64_t env_steps);

/// The learning rate after `env_steps` environment steps (see lr_decay_start).
double learning_rate_at(const A2CConfig& config, std::uint64_t env_steps);

/// The teacher loss's weight after `env_steps` environment steps (see teacher_decay_start).
float teacher_weight(const A2CConfig& config, std::uint64_t env_steps);

/// What the auxiliary head predicts, per step: the person's position in the robot frame
/// (x ahead, y to the left), each clipped to +-6 m and divided by 4, and the cosine and
/// sine of the person's heading relative to the robot's (walking away: cos 1; toward:
/// cos -1).
constexpr std::int64_t kAuxTargets = 4;
std::array<float, kAuxTargets> aux_target(double robot_x, double robot_y, double robot_yaw, double person_x,
                                          double person_y, double person_yaw);

/// From aux_target labels [M, kAuxTargets]: 1 where the person is within `distance` m of
/// the robot (distance <= 6, where the labels are clipped), else 0; [M] float.
torch::Tensor person_within(const torch::Tensor& aux_targets, double distance);
/// ...1 where the person is out of the camera's sight as the judge counts a step lost
/// (outside its horizontal field of view, or farther than its lost distance), else 0.
torch::Tensor person_unseen(const torch::Tensor& aux_targets);
/// ...1 where the person is more than `angle` rad off the robot's heading, in sight or out
/// of it, else 0: the steps where the teacher turns toward them.
torch::Tensor person_aside(const torch::Tensor& aux_targets, double angle);

struct Losses {
  torch::Tensor policy;   ///< -mean(A * log pi(a|s)), A detached
  torch::Tensor value;    ///< mean((R - V)^2)
  torch::Tensor entropy;  ///< mean entropy of pi
  torch::Tensor total;    ///< policy + value_coef * value - entropy_coef * entropy
};

/// The three loss terms from logits [M, A], values [M], actions [M] (int64), returns [M].
/// With `own` ([M] float, 1 where the learner drew the action itself), the policy gradient
/// is the mean over those steps only; the value and entropy terms cover every step.
Losses a2c_losses(const torch::Tensor& logits, const torch::Tensor& values, const torch::Tensor& actions,
                  const torch::Tensor& returns, const A2CConfig& config, const torch::Tensor& own = {});

/// One rollout: T steps x N environments of frames, actions, rewards and ends.
struct Rollout {
  Rollout(std::int64_t steps, std::int64_t envs, std::int64_t height, std::int64_t width);
  std::int64_t steps, envs;
  torch::Tensor frames;   ///< [T, N, H, W, 3] uint8, as received
  torch::Tensor starts;   ///< [T, N] bool: an episode starts at this step (LSTM state reset)
  torch::Tensor actions;  ///< [T, N] int64
  std::vector<float> rewards;  ///< T x N, time-major, already scaled
  std::vector<float> dones;    ///< T x N: the episode ended with this step's transition
  LstmState initial;           ///< the LSTM state before step 0, detached
  torch::Tensor aux_targets;   ///< [T, N, kAuxTargets] float: aux_target of each frame
  torch::Tensor aux_known;     ///< [T, N] float: 1 where the ground truth is known (the labels below hold)
  torch::Tensor teacher_actions;  ///< [T, N] int64: the teacher's action at each frame
  torch::Tensor own;              ///< [T, N] float: 1 where the learner drew the action, 0 where the teacher drove
  torch::Tensor last_frames;      ///< [N, H, W, 3] uint8: the frames after the last step (what the critic bootstraps from)
  torch::Tensor last_starts;      ///< [N] bool: an episode starts at those frames
};

struct UpdateStats {
  double policy_loss = 0, value_loss = 0, entropy = 0, grad_norm = 0, mean_return = 0;
  double aux_loss = 0;  ///< 0 without the auxiliary head
  double teacher_loss = 0;       ///< cross-entropy to the teacher's actions (0 without)
  double teacher_weight = 0;     ///< its weight in this update (teacher_weight())
  double teacher_agreement = 0;  ///< share of labelled steps where the policy's arg max is the teacher's
  /// The labelled steps with the person within teacher_near_distance (person_within), and
  /// out of sight (person_unseen): each one's share of the labelled steps, and the
  /// agreement over it (NaN where it has none).
  double near_share = 0, near_agreement = 0, unseen_share = 0, unseen_agreement = 0;
  double learning_rate = 0;      ///< the rate of this update's step (learning_rate_at())
};

/// The teacher's cross-entropy, mean over the steps with `known` = 1, from logits [M, A],
/// teacher actions [M] (int64) and known [M] (float); 0 where nothing is labelled. With
/// `known` holding weights (>= 0) rather than 0 and 1, the mean is weighted by them.
torch::Tensor teacher_loss(const torch::Tensor& logits, const torch::Tensor& teacher_actions,
                           const torch::Tensor& known);

class Learner {
 public:
  /// config.bf16_update is kept only where bf16_unavailable() is "".
  Learner(A2CNet net, const A2CConfig& config);
  /// Why the bf16_update it was asked for was declined (bf16_unavailable()'s words); "" where
  /// it was not asked for, or is kept.
  const std::string& bf16_declined() const { return bf16_declined_; }
  /// One A2C update from `rollout` and the critic's values of the states after its last
  /// step (`bootstrap`, [N]), `env_steps` into the training (for the teacher's schedule).
  /// With `bootstrap` empty, the learner's own critic gives them, from the rollout's
  /// last_frames on the LSTM state its forward pass through the rollout reached. Either
  /// way they are in the returns' units (with value_norm, the critic's output denormalised).
  UpdateStats update(const Rollout& rollout, const std::vector<float>& bootstrap, std::uint64_t env_steps = 0);
  A2CNet& net() { return net_; }
  torch::optim::Adam& optimizer() { return optimizer_; }
  const A2CConfig& config() const { return config_; }
  /// Updates this learner has made (a resumed one counts from 0 again).
  std::int64_t updates() const { return updates_; }
  /// The auxiliary head and its own optimizer (so that checkpoints without one still
  /// load); null unless config().aux_coef > 0.
  torch::nn::Linear& aux_head() { return aux_; }
  torch::optim::Adam* aux_optimizer() { return aux_optimizer_.get(); }
  /// The running statistics of the returns that config().value_norm normalises the
  /// critic's targets by (kept in checkpoints); unset until the first update sets them.
  struct ValueStats {
    double mean = 0.0, var = 1.0;
    bool set = false;
  };
  const ValueStats& value_stats() const { return stats_; }
  void set_value_stats(const ValueStats& s) { stats_ = s; }

 private:
  A2CNet net_;
  A2CConfig config_;
  torch::optim::Adam optimizer_;
  torch::nn::Linear aux_{nullptr};
  std::unique_ptr<torch::optim::Adam> aux_optimizer_;
  std::int64_t updates_ = 0;
  ValueStats stats_;
  std::string bf16_declined_;
};

/// An action from logits [A]: the arg max when greedy, else a draw from the softmax with
/// one number of `rng` (episode::uniform, the same on every standard library).
int choose_action(const torch::Tensor& logits, bool greedy, std::mt19937_64& rng);

/// What a checkpoint holds beside the weights.
struct TrainingState {
  std::uint64_t episodes = 0;   ///< episodes finished
  std::uint64_t env_steps = 0;  ///< actions taken, over all environments
  std::uint64_t updates = 0;
  double best_score = -1e300;   ///< best mean accumulated reward of recent episodes
  /// Whether the checkpoint's network standardised each frame (load_checkpoint says; the
  /// learner's own setting wins, so a run may switch it on for a network trained without).
  bool frame_norm = false;
};

/// Policy file: the network's configuration and weights only (what `eval` loads). With
/// `half`, the weights are stored in 16-bit floats (half the size; loaded back as 32-bit).
void save_policy(A2CNet& net, const std::string& path, bool half = false);
/// Loads a policy file into a new network; throws std::runtime_error with one line naming
/// the file and what does not match (not a policy file, other shapes).
A2CNet load_policy(const std::string& path);

/// Checkpoint: weights, optimizer state and training state (and the auxiliary head with its
/// optimizer, where the learner has one), written to a temporary file and renamed into
/// place, so a killed writer never leaves half a checkpoint.
void save_checkpoint(Learner& learner, const TrainingState& state, const std::string& path);
/// Restores what save_checkpoint wrote into `learner` (same network shape, its frame
/// normalisation may differ: see TrainingState::frame_norm); throws
/// std::runtime_error with one line naming the file on any mismatch. A learner with an
/// auxiliary head resumed from a checkpoint without one starts that head afresh; one
/// without ignores the head in the file.
TrainingState load_checkpoint(Learner& learner, const std::string& path);

}  // namespace follow::a2c
