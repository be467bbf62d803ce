#include "a2c_agent/config.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <stdexcept>

namespace follow::a2c {
namespace {

using Json = nlohmann::ordered_json;

std::string number(double v) {  // std::to_string would print 1e-7 as 0.000000
  char b[32];
  std::snprintf(b, sizeof b, "%.15g", v);
  return b;
}

// "--flag V: must be ..." when v is outside [lo, hi] (or not above lo, with open_lo).
std::string outside(const char* flag, double v, double lo, double hi, bool open_lo = false) {
  if (std::isfinite(v) && (open_lo ? v > lo : v >= lo) && v <= hi) return "";
  return std::string(flag) + " " + number(v) + ": must be " + (open_lo ? "> " : "in [") + number(lo) +
         (open_lo ? "" : ", " + number(hi) + "]") + (open_lo && hi < 1e300 ? " and <= " + number(hi) : "");
}

// A flag of two environment-step counts, START END.
void add_step_range(CLI::App& app, const char* flag, std::uint64_t& start, std::uint64_t& end, const std::string& help) {
  app.add_option_function<std::vector<std::uint64_t>>(
         flag,
         [&start, &end](const std::vector<std::uint64_t>& v) {
           start = v[0];
           end = v[1];
         },
         help)
      ->expected(2);
}

}  // namespace

void add_training_flags(CLI::App& app, TrainingOptions& o) {
  A2CConfig& c = o.a2c;
  app.add_option("--lr", c.learning_rate, "Adam learning rate")->capture_default_str();
  add_step_range(app, "--lr-decay", c.lr_decay_start, c.lr_decay_end,
                 "START END, environment steps: the learning rate holds until START, then falls linearly to 0 at END "
                 "(default: constant)");
  app.add_option("--gamma", c.gamma, "discount")->capture_default_str();
  app.add_option("--entropy", c.entropy_coef, "entropy bonus")->capture_default_str();
  app.add_option("--value-coef", c.value_coef, "weight of the critic's loss")->capture_default_str();
  app.add_option("--max-grad-norm", c.max_grad_norm, "gradient norm clip")->capture_default_str();
  app.add_option("--rollout", c.rollout, "steps per environment between updates")->capture_default_str();
  app.add_option("--reward-scale", c.reward_scale, "rewards are multiplied by this for learning")->capture_default_str();
  app.add_option("--reward-floor", c.reward_floor,
                 "learning only: Eq. 1 rewards below this count as this (default: none, the paper's)");
  app.add_option("--collision-penalty", c.collision_penalty,
                 "learning only: subtracted on the last step of an episode a collision ended")
      ->capture_default_str();
  app.add_option("--critic-warmup", c.critic_warmup,
                 "the first N updates train the critic head alone (for a fine-tune with --resume on a new task)")
      ->capture_default_str();
  app.add_option("--aux-coef", c.aux_coef,
                 "learning only: weight of an auxiliary loss predicting the person's relative pose from the frames, "
                 "labelled by the simulator (0: none, the paper's)")
      ->capture_default_str();
  app.add_option("--teacher-coef", c.teacher_coef,
                 "learning only: weight of a cross-entropy to the oracle follower's action on the simulator's ground "
                 "truth, at the steps the agent visits (0: none, the paper's)")
      ->capture_default_str();
  add_step_range(app, "--teacher-decay", c.teacher_decay_start, c.teacher_decay_end,
                 "learning only: START END, environment steps over which the teacher's weight falls linearly to 0 "
                 "(default: constant)");
  app.add_option("--teacher-near-weight", c.teacher_near_weight,
                 "learning only: the teacher's cross-entropy counts this many times over at the steps where the person "
                 "is within --teacher-near-distance of the robot (1: every step alike)")
      ->capture_default_str();
  app.add_option("--teacher-near-distance", c.teacher_near_distance,
                 "learning only: m; where --teacher-near-weight applies, and where the log's near-person agreement is "
                 "measured")
      ->capture_default_str();
  app.add_option("--teacher-aside-weight", c.teacher_aside_weight,
                 "learning only: the teacher's cross-entropy counts this many times over at the steps where the person "
                 "is more than --teacher-aside-angle off the robot's heading, in sight or not (1: every step alike)")
      ->capture_default_str();
  app.add_option("--teacher-aside-angle", c.teacher_aside_angle,
                 "learning only: rad; where --teacher-aside-weight applies (the default: the teacher's turn threshold)")
      ->capture_default_str();
  app.add_option("--pg-coef", c.pg_coef,
                 "weight of the policy-gradient term (1: the paper's; 0 with a teacher: the actor learns by imitation "
                 "alone)")
      ->capture_default_str();
  app.add_option_function<std::vector<double>>(
         "--teacher-drive",
         [&c](const std::vector<double>& v) {
           if (!(v[1] >= 1.0 && v[1] <= 1e12))
             throw CLI::ValidationError("--teacher-drive", "END " + number(v[1]) + " must be at least 1 step");
           c.teacher_drive = v[0];
           c.teacher_drive_end = static_cast<std::uint64_t>(v[1]);
         },
         "learning only: P END, the probability that the teacher's action is taken in place of the learner's, "
         "falling linearly from P to 0 at END environment steps (default: never)")
      ->expected(2);
  app.add_flag("--value-norm", c.value_norm,
               "learning only: the critic learns returns normalised by running statistics (PopArt; default: off, the "
               "paper's)");
  app.add_flag("--advantage-norm", c.advantage_norm,
               "learning only: advantages normalised over each update to mean 0, deviation 1 (default: off, the "
               "paper's)");
  app.add_flag("--bf16-update", c.bf16_update,
               "learning only: the update's forward pass in bfloat16 (CPU autocast; weights, gradients, Adam and the "
               "losses stay 32-bit, the acting policy too)");
  app.add_flag("--frame-norm", o.frame_norm,
               "learning only: the network standardises each frame (mean 0, deviation 1) rather than scaling it to "
               "[0, 1], so brightness and contrast do not change its input (default: off, the paper's; the policy "
               "file records it)");
  app.add_flag("--prev-action", o.prev_action,
               "learning only: the network's LSTM also takes the action taken before each frame (one-hot, zeros at an "
               "episode's start), so it knows how it has just moved where the frame cannot tell (default: off, the "
               "paper's; the policy file records it)");
  app.add_option("--teacher-clearance", o.teacher_clearance,
                 "m from the robot's centre a teacher that keeps clear keeps from walls and obstacles")
      ->capture_default_str();
  app.add_option("--teacher-lead", o.teacher_lead,
                 "learning only: with the person close and nearly straight ahead, where the teacher would turn toward "
                 "whichever side they stand on, it turns toward where they will be this many seconds on, at the "
                 "velocity they kept over the last step (0: the plain teacher)")
      ->capture_default_str();
  app.add_flag("--synchronous,!--overlap-update", o.synchronous,
               "--synchronous: the paper's strictly synchronous A2C, the environments waiting while the learner "
               "updates (the default); --overlap-update: the update runs on its own thread beside the next rollout, "
               "which acts with the weights one update old (faster; not yet shown to learn as well)");
  app.add_option("--checkpoint-every", o.checkpoint_every, "episodes between checkpoints")->capture_default_str();
  app.add_option("--resume", o.resume, "a checkpoint (RUN/agent/latest.pt) to go on from")->check(CLI::ExistingFile);
}

std::string check_training_options(const TrainingOptions& o) {
  const A2CConfig& c = o.a2c;
  for (const std::string& why :
       {outside("--lr", c.learning_rate, 0.0, 1.0, true), outside("--gamma", c.gamma, 0.0, 1.0),
        outside("--entropy", c.entropy_coef, 0.0, 10.0), outside("--value-coef", c.value_coef, 0.0, 100.0),
        outside("--max-grad-norm", c.max_grad_norm, 0.0, 1e300, true),
        outside("--rollout", static_cast<double>(c.rollout), 1.0, 10000.0),
        outside("--reward-scale", c.reward_scale, 0.0, 1e300, true),
        outside("--collision-penalty", c.collision_penalty, 0.0, 1e6),
        outside("--critic-warmup", static_cast<double>(c.critic_warmup), 0.0, 1e6),
        outside("--aux-coef", c.aux_coef, 0.0, 100.0), outside("--teacher-coef", c.teacher_coef, 0.0, 100.0),
        outside("--teacher-near-weight", c.teacher_near_weight, 0.0, 100.0, true),
        // 6 m: where the learner's labels clip the person's position (labels.cpp, kClipMetres).
        outside("--teacher-near-distance", c.teacher_near_distance, 0.0, 6.0, true),
        outside("--teacher-aside-weight", c.teacher_aside_weight, 0.0, 100.0, true),
        outside("--teacher-aside-angle", c.teacher_aside_angle, 0.0, M_PI, true),
        outside("--pg-coef", c.pg_coef, 0.0, 100.0), outside("--teacher-drive", c.teacher_drive, 0.0, 1.0),
        outside("--teacher-clearance", o.teacher_clearance, 0.0, 5.0),
        outside("--teacher-lead", o.teacher_lead, 0.0, 5.0),
        outside("--checkpoint-every", o.checkpoint_every, 1.0, 1e6)})
    if (!why.empty()) return why;
  if (std::isnan(c.reward_floor)) return "--reward-floor: not a number";
  const bool teacher = c.teacher_coef > 0.0f;
  if ((c.lr_decay_end != 0 || c.lr_decay_start != 0) && c.lr_decay_end <= c.lr_decay_start)
    return "--lr-decay " + std::to_string(c.lr_decay_start) + " " + std::to_string(c.lr_decay_end) +
           ": END must be past START";
  if (c.teacher_decay_end != 0 || c.teacher_decay_start != 0) {
    if (c.teacher_decay_end <= c.teacher_decay_start)
      return "--teacher-decay " + std::to_string(c.teacher_decay_start) + " " + std::to_string(c.teacher_decay_end) +
             ": END must be past START";
    if (!teacher) return "--teacher-decay needs a teacher (--teacher-coef > 0)";
  }
  if (c.teacher_near_weight != 1.0f && !teacher) return "--teacher-near-weight needs a teacher (--teacher-coef > 0)";
  if (c.teacher_aside_weight != 1.0f && !teacher) return "--teacher-aside-weight needs a teacher (--teacher-coef > 0)";
  if (c.teacher_drive > 0.0 && !teacher) return "--teacher-drive needs a teacher (--teacher-coef > 0)";
  if (o.teacher_lead > 0.0 && !teacher) return "--teacher-lead needs a teacher (--teacher-coef > 0)";
  if (c.pg_coef == 0.0f && !teacher) return "--pg-coef 0 needs a teacher (--teacher-coef > 0)";
  if (!o.teacher_worlds.empty() && !teacher) return "--safe-teacher (a2c_agent --teacher-world) needs a teacher (--teacher-coef > 0)";
  if (!o.teacher_pool.empty() && !teacher) return "--safe-teacher (a2c_agent --teacher-pool) needs a teacher (--teacher-coef > 0)";
  return "";
}

void write_training_options(const std::string& file, const TrainingOptions& o) {
  const A2CConfig& c = o.a2c;
  Json j;
  j["lr"] = c.learning_rate;
  j["lr_decay"] = {c.lr_decay_start, c.lr_decay_end};
  j["gamma"] = c.gamma;
  j["entropy"] = c.entropy_coef;
  j["value_coef"] = c.value_coef;
  j["max_grad_norm"] = c.max_grad_norm;
  j["rollout"] = c.rollout;
  j["reward_scale"] = c.reward_scale;
  j["reward_floor"] = std::isfinite(c.reward_floor) ? Json(c.reward_floor) : Json(nullptr);  // null: none
  j["collision_penalty"] = c.collision_penalty;
  j["critic_warmup"] = c.critic_warmup;
  j["aux_coef"] = c.aux_coef;
  j["teacher_coef"] = c.teacher_coef;
  j["teacher_decay"] = {c.teacher_decay_start, c.teacher_decay_end};
  j["teacher_near"] = {c.teacher_near_weight, c.teacher_near_distance};
  j["teacher_aside"] = {c.teacher_aside_weight, c.teacher_aside_angle};
  j["pg_coef"] = c.pg_coef;
  j["teacher_drive"] = {c.teacher_drive, c.teacher_drive_end};
  j["value_norm"] = c.value_norm;
  j["advantage_norm"] = c.advantage_norm;
  j["bf16_update"] = c.bf16_update;
  j["frame_norm"] = o.frame_norm;
  j["prev_action"] = o.prev_action;
  j["teacher_clearance"] = o.teacher_clearance;
  j["teacher_lead"] = o.teacher_lead;
  j["teacher_worlds"] = o.teacher_worlds;
  if (!o.teacher_pool.empty()) j["teacher_pool"] = o.teacher_pool;
  j["seed"] = o.seed;
  j["checkpoint_every"] = o.checkpoint_every;
  j["synchronous"] = o.synchronous;
  j["resume"] = o.resume;
  std::ofstream out(file + ".tmp");
  out << j.dump(2) << "\n";
  if (!out.flush()) throw std::runtime_error(file + ": cannot write");
  out.close();
  if (std::rename((file + ".tmp").c_str(), file.c_str()) != 0) throw std::runtime_error(file + ": cannot write");
}

TrainingOptions read_training_options(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot read");
  Json j;
  try {
    j = Json::parse(in);
  } catch (const Json::exception& e) {
    throw std::runtime_error(file + ": not JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw std::runtime_error(file + ": not a JSON object of training options");
  std::set<std::string> seen;
  auto take = [&](const char* key, auto& into) {
    seen.insert(key);
    const auto it = j.find(key);
    if (it == j.end()) throw std::runtime_error(file + ": no \"" + key + "\"");
    try {
      it->get_to(into);
    } catch (const Json::exception&) {
      throw std::runtime_error(file + ": \"" + key + "\" is " + it->type_name() + ", not what the option takes");
    }
  };
  TrainingOptions o;
  A2CConfig& c = o.a2c;
  take("lr", c.learning_rate);
  seen.insert("lr_decay");  // absent in the files of runs before it existed: constant
  if (j.contains("lr_decay")) {
    std::vector<std::uint64_t> lr_decay;
    take("lr_decay", lr_decay);
    if (lr_decay.size() != 2) throw std::runtime_error(file + ": lr_decay holds two numbers");
    c.lr_decay_start = lr_decay[0];
    c.lr_decay_end = lr_decay[1];
  }
  take("gamma", c.gamma);
  take("entropy", c.entropy_coef);
  take("value_coef", c.value_coef);
  take("max_grad_norm", c.max_grad_norm);
  take("rollout", c.rollout);
  take("reward_scale", c.reward_scale);
  seen.insert("reward_floor");
  if (j.contains("reward_floor") && !j["reward_floor"].is_null()) take("reward_floor", c.reward_floor);
  take("collision_penalty", c.collision_penalty);
  take("critic_warmup", c.critic_warmup);
  take("aux_coef", c.aux_coef);
  take("teacher_coef", c.teacher_coef);
  std::vector<std::uint64_t> decay;
  take("teacher_decay", decay);
  std::vector<double> drive;
  take("teacher_drive", drive);
  if (decay.size() != 2 || drive.size() != 2) throw std::runtime_error(file + ": teacher_decay and teacher_drive hold two numbers each");
  c.teacher_decay_start = decay[0];
  c.teacher_decay_end = decay[1];
  c.teacher_drive = drive[0];
  c.teacher_drive_end = static_cast<std::uint64_t>(drive[1]);
  // A weight and where it applies; absent in the files of runs before it existed: every step alike.
  auto take_weight = [&](const char* key, const char* second, float& weight, double& where) {
    seen.insert(key);
    if (!j.contains(key)) return;
    std::vector<double> v;
    take(key, v);
    if (v.size() != 2)
      throw std::runtime_error(file + ": " + key + " holds two numbers (weight, " + second + ")");
    weight = static_cast<float>(v[0]);
    where = v[1];
  };
  take_weight("teacher_near", "distance", c.teacher_near_weight, c.teacher_near_distance);
  take_weight("teacher_aside", "angle", c.teacher_aside_weight, c.teacher_aside_angle);
  take("pg_coef", c.pg_coef);
  for (auto [key, flag] : {std::pair<const char*, bool*>{"value_norm", &c.value_norm},
                           {"advantage_norm", &c.advantage_norm},
                           {"bf16_update", &c.bf16_update},
                           {"frame_norm", &o.frame_norm},
                           {"prev_action", &o.prev_action}}) {
    seen.insert(key);  // absent in the files of runs before they existed: off
    if (j.contains(key)) take(key, *flag);
  }
  take("teacher_clearance", o.teacher_clearance);
  seen.insert("teacher_lead");  // absent in the files of runs before it existed: where the person stands
  if (j.contains("teacher_lead")) take("teacher_lead", o.teacher_lead);
  take("teacher_worlds", o.teacher_worlds);
  seen.insert("teacher_pool");  // only where the environments play a pool of worlds
  if (j.contains("teacher_pool")) take("teacher_pool", o.teacher_pool);
  take("seed", o.seed);
  take("checkpoint_every", o.checkpoint_every);
  seen.insert("synchronous");  // absent in the files of runs before it existed: synchronous
  o.synchronous = true;
  if (j.contains("synchronous")) take("synchronous", o.synchronous);
  take("resume", o.resume);
  for (const auto& [key, value] : j.items())
    if (!seen.count(key)) throw std::runtime_error(file + ": unknown option \"" + key + "\"");
  if (const std::string why = check_training_options(o); !why.empty()) throw std::runtime_error(file + ": " + why);
  return o;
}

}  // namespace follow::a2c
