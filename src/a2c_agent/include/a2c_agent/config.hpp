#pragma once
// Every option of a training run, with no LibTorch: the numbers of the A2C update and the
// learning-only extras (a teacher, an auxiliary loss, a reward floor), their checks, their
// command-line flags, and the file a run keeps them in. `orchestrator train` and
// `a2c_agent --mode train` bind the same flags from here, and the orchestrator hands the
// agent one file (RUN/agent_config.json) instead of forwarding them one by one.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace follow::a2c {

/// The A2C update and what it learns from. Table 3's values are the defaults.
struct A2CConfig {
  double learning_rate = 1e-4;
  /// ...constant where both are 0; else it holds until lr_decay_start environment steps
  /// and falls linearly to 0 at lr_decay_end (and stays 0 after): a stable-then-decay
  /// schedule, which lets a short run settle where a constant rate keeps it noisy.
  std::uint64_t lr_decay_start = 0;
  std::uint64_t lr_decay_end = 0;
  float gamma = 0.99f;
  float entropy_coef = 0.01f;
  float value_coef = 0.5f;
  double max_grad_norm = 40.0;
  std::int64_t rollout = 20;   ///< T: steps per environment between updates
  float reward_scale = 0.1f;   ///< rewards are multiplied by this for learning only
  /// Learning only (see learning_reward): Eq. 1 rewards below this count as this...
  double reward_floor = -std::numeric_limits<double>::infinity();
  /// ...and the last step of an episode a collision ended costs this much more. The
  /// paper's: none.
  double collision_penalty = 0.0;
  /// The first this many updates of a learner train the critic head alone (the actor and
  /// the shared encoder stay as they are): a fine-tune on a new task or reward lets the
  /// critic catch up before its advantages move the policy. The paper's: none.
  std::int64_t critic_warmup = 0;
  /// Learning only: weight of an auxiliary loss in which a head on the LSTM's output
  /// predicts the person's pose relative to the robot (aux_target) from the frames seen so
  /// far, with the simulator's ground truth as the label. It shapes what the encoder
  /// learns to see; the policy still acts on frames alone, and the head is not part of a
  /// policy file. The paper's: none (0).
  float aux_coef = 0.0f;
  /// Learning only: weight of a privileged-teacher loss, the cross-entropy between the
  /// policy and the oracle follower's action on the simulator's ground truth at each step
  /// the agent itself visited (DAgger's labels on the learner's own rollouts). The policy
  /// still acts on frames alone and still learns Eq. 1 by A2C beside it. The paper's: none.
  float teacher_coef = 0.0f;
  /// ...constant where both are 0; else it falls linearly from teacher_coef at
  /// teacher_decay_start environment steps to 0 at teacher_decay_end, as in kickstarting:
  /// the teacher gets the learner to see and follow the person, then Eq. 1 (and any
  /// collision penalty) alone refine what the obstacle-blind teacher cannot teach.
  std::uint64_t teacher_decay_start = 0;
  std::uint64_t teacher_decay_end = 0;
  /// Learning only: the teacher's cross-entropy at the steps where the person is within
  /// teacher_near_distance m of the robot (ground truth) counts this many times a step
  /// farther away, the loss staying a weighted mean. Those steps are where the person may
  /// walk back into a robot that goes on forward. 1 (the default): every step alike.
  float teacher_near_weight = 1.0f;
  /// ...and that distance, m; also where the log's near-person agreement is measured. The
  /// default is the distance the oracle follows at, the reward's d.
  double teacher_near_distance = 2.0;
  /// Learning only: likewise at the steps where the person is more than teacher_aside_angle
  /// rad off the robot's heading (ground truth), in sight or out of it: where the teacher
  /// turns toward them, and where a policy that walks on loses them. The two weights
  /// multiply where both apply. 1 (the default): every step alike.
  float teacher_aside_weight = 1.0f;
  /// ...and that angle, rad. The default is the teacher's own turn threshold
  /// (oracle_action's).
  double teacher_aside_angle = 0.25;
  /// Weight of the policy-gradient term. The paper's: 1. At 0, with a teacher, the actor
  /// learns by imitation alone (DAgger on the learner's own rollouts); the critic still
  /// learns Eq. 1's values and the entropy bonus still applies.
  float pg_coef = 1.0f;
  /// Learning only: the probability that the teacher's action is taken in place of the
  /// learner's draw, falling linearly from this at 0 environment steps to 0 at
  /// teacher_drive_end (DAgger's mixture of expert and learner). The learner then sees the
  /// states of following (the person in view) from its first episode. Steps the teacher
  /// drove are left out of the policy gradient; their labels and values still count. The
  /// paper's: none (0).
  double teacher_drive = 0.0;
  std::uint64_t teacher_drive_end = 0;
  /// Learning only: the critic learns returns normalised by running statistics of the
  /// returns (PopArt, van Hasselt et al. 2016): its head is rescaled as the statistics
  /// move so that the values it stands for are kept, the first update setting them from
  /// its own returns. The critic then starts at the returns' mean, not at 0, and its loss
  /// and gradient are of the order of 1 whatever the reward's scale. The paper's: off.
  bool value_norm = false;
  /// Learning only: the policy gradient's advantages normalised over each update to mean 0
  /// and standard deviation 1. The paper's: off.
  bool advantage_norm = false;
  /// Learning only: the update's forward pass (the convolutions, the LSTM's and the heads'
  /// products) runs in bfloat16 under LibTorch's CPU autocast; the weights, their
  /// gradients, Adam and every loss stay 32-bit, and so does the acting policy. The paper's
  /// (and the default): off.
  bool bf16_update = false;
};

/// What a training run takes beyond its scenarios.
struct TrainingOptions {
  A2CConfig a2c;
  std::uint64_t seed = 1;     ///< the initial weights
  int checkpoint_every = 50;  ///< episodes between checkpoints
  std::string resume;         ///< a checkpoint to go on from
  /// The world file of each environment (one for all, or one per namespace); with them
  /// the teacher keeps clear of their walls and obstacles.
  std::vector<std::string> teacher_worlds;
  /// A scenario pool file (follow_scenario/pool.hpp): the teacher keeps clear of the world
  /// of the scenario each episode's RESET names, in place of teacher_worlds.
  std::string teacher_pool;
  double teacher_clearance = 0.42;  ///< m from the robot's centre
  /// s ahead the teacher looks where its rule would turn either way (the person close and
  /// nearly straight ahead): it turns toward where they will be at the velocity they kept
  /// over the last step (follow_policies::PersonLead); 0 is the plain teacher.
  double teacher_lead = 0.0;
  /// The paper's strictly synchronous A2C (the default): the environments wait while the
  /// learner updates, and every rollout is collected with the weights of the update just
  /// made. Otherwise (--overlap-update) the update runs on its own thread while the next
  /// rollout is collected with the weights before it: the acting policy lags the learner by
  /// one update. Faster, but not yet shown to learn as well (docs/benchmarks.md).
  bool synchronous = true;
  /// A new network standardises each frame (NetConfig::frame_norm); on --resume this
  /// run's setting wins over the checkpoint's.
  bool frame_norm = false;
  /// A new network's LSTM takes the previous action (NetConfig::prev_action). A checkpoint
  /// resumes only into a network that does as it did.
  bool prev_action = false;
};

/// Binds every training flag (--lr ... --teacher-clearance, --checkpoint-every, --resume)
/// to `o` on `app`. Pairs (--teacher-decay START END, --teacher-drive P END) are checked
/// as they are parsed. The seed and the worlds are left to the caller, whose meaning of
/// them differs (the orchestrator's --seed is the run's; --safe-teacher names the worlds).
void add_training_flags(CLI::App& app, TrainingOptions& o);

/// What is wrong with `o` as a whole, in one line naming the flag ("" when nothing is).
std::string check_training_options(const TrainingOptions& o);

/// The options as JSON, every field named as its flag is (lr, teacher_decay, ...).
void write_training_options(const std::string& file, const TrainingOptions& o);
/// Reads what write_training_options wrote; throws std::runtime_error naming the file and
/// the key that is missing, of the wrong type, or unknown, and what check_training_options
/// finds wrong.
TrainingOptions read_training_options(const std::string& file);

}  // namespace follow::a2c
