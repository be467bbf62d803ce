// a2c_agent: the learned policy over DDS, for one environment or several
// (--namespace /env0,/env1,...).
//   train: synchronous batched A2C. Each step waits for the next frame of every
//          environment, runs one batched forward pass, samples the actions and publishes
//          them; every T steps it updates from the rollout. Checkpoints (weights, optimizer,
//          counters, sampling RNG) go to --out atomically every K episodes and at exit,
//          with the policy file beside them.
//   eval:  loads a policy file and acts on each environment as its frame arrives, greedy
//          unless --sample; no optimizer in memory.
// The LSTM state of an environment is reset at the first step of each of its episodes.
#include <CLI/CLI.hpp>
#include <malloc.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>

#include "a2c_agent/a2c.hpp"
#include "a2c_agent/returns.hpp"
#include "follow_dds/participant.hpp"
#include "follow_dds/waiter.hpp"
#include "follow_node/env_link.hpp"
#include "follow_node/shutdown.hpp"
#include "sim_bridge/episode_sim.hpp"
#include "sim_bridge/teacher.hpp"

namespace {

namespace fs = std::filesystem;
namespace a2c = follow::a2c;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string mode = "train";
  std::string out;       // train: checkpoints and train_log.csv
  std::string policy;    // eval: the policy file
  std::string resume;    // train: a checkpoint to go on from
  std::string episode_log;  // append each finished episode's record here
  bool sample = false;   // eval: sample instead of greedy
  std::uint64_t seed = 1;
  int checkpoint_every = 50;
  a2c::A2CConfig config;
  // train: the world of each environment (one for all, or one per namespace); with them
  // the teacher keeps clear of their walls and obstacles
  std::vector<std::string> teacher_worlds;
  follow::sim::SafeTeacherOptions safe_teacher;
};

struct EnvSlot {
  std::unique_ptr<follow::node::EnvLink> link;
  std::optional<follow::node::PolicyStep> ready;  // a frame waiting for its action
  std::optional<std::size_t> transition;          // rollout index awaiting its reward
  bool start = true;                              // the ready frame starts an episode
  double episode_return = 0.0;
  std::optional<follow::sim::ClearanceMap> map;   // its world, for a teacher that keeps clear
};

// The episode ended with this step, by the robot touching a wall, an obstacle or the person.
bool collision_ended(const follow::node::PolicyStep& step) {
  namespace R = follow_msgs::msg::StepReward_Constants;
  return step.status == R::FAILURE && (step.cause == R::CAUSE_COLLISION_WALL || step.cause == R::CAUSE_COLLISION_OBSTACLE ||
                                       step.cause == R::CAUSE_COLLISION_PERSON);
}

class Agent {
 public:
  Agent(follow::dds::Participant& p, const std::vector<std::string>& namespaces, Options o)
      : options_(std::move(o)), rng_(options_.seed) {
    for (const auto& ns : namespaces) {
      EnvSlot e;
      e.link = std::make_unique<follow::node::EnvLink>(p, ns, follow::node::EnvLinkOptions{"policy", ground_truth()});
      e.link->add_to(waiter_);
      envs_.push_back(std::move(e));
    }
    if (!options_.teacher_worlds.empty()) {
      auto maps = follow::sim::load_clearance_maps(options_.teacher_worlds, envs_.size(), "--teacher-world");
      for (std::size_t k = 0; k < envs_.size(); ++k) envs_[k].map.emplace(std::move(maps[k]));
    }
    const auto n = static_cast<std::int64_t>(envs_.size());
    if (!options_.episode_log.empty()) episode_log_ = std::make_unique<follow::node::EpisodeLog>(options_.episode_log);
    torch::manual_seed(options_.seed);
    if (options_.mode == "eval") {
      net_ = a2c::load_policy(options_.policy);
    } else {
      learner_ = std::make_unique<a2c::Learner>(a2c::A2CNet(a2c::NetConfig{}), options_.config);
      net_ = learner_->net();
      if (!options_.resume.empty()) {
        state_ = a2c::load_checkpoint(*learner_, options_.resume);
        if (!state_.rng.empty()) std::istringstream(state_.rng) >> rng_;
        std::fprintf(stderr, "a2c_agent: resumed %s: %llu episodes, %llu steps, %llu updates\n",
                     options_.resume.c_str(), static_cast<unsigned long long>(state_.episodes),
                     static_cast<unsigned long long>(state_.env_steps), static_cast<unsigned long long>(state_.updates));
        steps_at_start_ = state_.env_steps;  // steps/s counts this process's steps
      }
      const auto& c = net_->config();
      rollout_ = std::make_unique<a2c::Rollout>(options_.config.rollout, n, c.height, c.width);
      fs::create_directories(options_.out);
      log_.open(fs::path(options_.out) / "train_log.csv", std::ios::app);
      if (log_.tellp() == 0)
        log_ << "update,env_steps,episodes,policy_loss,value_loss,entropy,mean_return,grad_norm,steps_per_s,"
                "mean_episode_reward,aux_loss,teacher_loss,teacher_agreement\n";
    }
    std::fprintf(stderr, "a2c_agent: %s, %zu environment(s), %s\n", options_.mode.c_str(), envs_.size(),
                 net_->describe().c_str());
    lstm_ = net_->initial_state(n);
    t0_ = Clock::now();
  }

  int spin() {
    while (!follow::node::shutdown_requested()) {
      const auto t0 = Clock::now();
      waiter_.wait(100ms);
      const auto t1 = Clock::now();
      for (std::size_t k = 0; k < envs_.size(); ++k) {
        for (auto& step : envs_[k].link->poll()) receive(k, std::move(step));
        envs_[k].link->report();
      }
      const auto t2 = Clock::now();
      act();
      waiting_ += t1 - t0;
      receiving_ += t2 - t1;
      acting_ += Clock::now() - t2;
    }
    std::fprintf(stderr, "a2c_agent: %llu steps; %.1f s waiting for the environments, %.1f s taking their messages, "
                 "%.1f s acting, of which %.1f s updating\n",
                 static_cast<unsigned long long>(state_.env_steps), seconds(waiting_), seconds(receiving_),
                 seconds(acting_), seconds(updating_));
    if (learner_) checkpoint();
    for (auto& e : envs_) e.link->report_stopping();
    return 0;
  }

 private:
  void receive(std::size_t k, follow::node::PolicyStep step) {
    EnvSlot& e = envs_[k];
    const auto& c = net_->config();
    if (step.image.height() != static_cast<std::uint32_t>(c.height) ||
        step.image.width() != static_cast<std::uint32_t>(c.width))
      throw std::runtime_error("frames on " + e.link->ros_namespace() + " are " + std::to_string(step.image.width()) +
                               "x" + std::to_string(step.image.height()) + ", the policy's network takes " +
                               std::to_string(c.width) + "x" + std::to_string(c.height));
    const bool first = step.step == 0;
    if (e.transition) {
      // The reward of the last action; a first step means that episode was abandoned
      // (a node failed): it ends there with no reward.
      const std::size_t i = *e.transition;
      if (learner_) {
        const auto& cfg = options_.config;
        rollout_->rewards[i] =
            first ? 0.0f
                  : follow::a2c::learning_reward(step.reward, collision_ended(step), cfg.reward_floor,
                                                 cfg.collision_penalty, cfg.reward_scale);
        rollout_->dones[i] = (first || !step.running) ? 1.0f : 0.0f;
      }
      e.transition.reset();
    }
    if (first) {
      e.start = true;
      e.episode_return = 0.0;
    } else {
      e.episode_return += step.reward;
    }
    if (!step.running) {  // the episode ended here
      if (episode_log_ && step.finished) episode_log_->append(*step.finished);
      ++state_.episodes;
      recent_.push_back(e.episode_return);
      if (recent_.size() > 20) recent_.pop_front();
      if (learner_ && options_.checkpoint_every > 0 && state_.episodes % options_.checkpoint_every == 0) checkpoint();
      e.ready.reset();
      return;
    }
    e.ready = std::move(step);
  }

  // Training waits for every environment (one batched step of all); evaluation acts on
  // whichever are ready.
  void act() {
    std::vector<std::int64_t> idx;
    for (std::size_t k = 0; k < envs_.size(); ++k)
      if (envs_[k].ready) idx.push_back(static_cast<std::int64_t>(k));
    if (idx.empty() || (learner_ && idx.size() != envs_.size())) return;
    const auto& c = net_->config();
    const auto n = static_cast<std::int64_t>(idx.size());
    const std::size_t frame_bytes = static_cast<std::size_t>(c.height * c.width * 3);
    torch::Tensor frames = torch::empty({n, c.height, c.width, 3}, torch::kUInt8);
    torch::Tensor starts = torch::empty({n}, torch::kBool);
    for (std::int64_t j = 0; j < n; ++j) {
      EnvSlot& e = envs_[static_cast<std::size_t>(idx[static_cast<std::size_t>(j)])];
      std::memcpy(frames.data_ptr<std::uint8_t>() + static_cast<std::size_t>(j) * frame_bytes,
                  e.ready->image.data().data(), frame_bytes);
      starts[j] = e.start;
    }
    const torch::Tensor index = torch::tensor(idx, torch::kInt64);
    a2c::LstmState s{lstm_.h.index_select(0, index), lstm_.c.index_select(0, index)};
    s = a2c::mask_state(s, starts);
    const torch::Tensor obs = a2c::frames_to_input(frames);
    if (learner_ && row_ == rollout_->steps) update(obs, s);
    if (learner_ && row_ == 0) rollout_->initial = {s.h.detach().clone(), s.c.detach().clone()};
    a2c::StepOutput out;
    {
      torch::NoGradGuard no_grad;
      out = net_->step(obs, s);
    }
    lstm_.h.index_copy_(0, index, out.state.h);
    lstm_.c.index_copy_(0, index, out.state.c);
    const bool greedy = !learner_ && !options_.sample;
    const double drive = learner_ ? a2c::teacher_drive_probability(options_.config, state_.env_steps) : 0.0;
    for (std::int64_t j = 0; j < n; ++j) {
      EnvSlot& e = envs_[static_cast<std::size_t>(idx[static_cast<std::size_t>(j)])];
      int a = a2c::choose_action(out.logits[j], greedy, rng_);
      if (learner_) {
        const std::int64_t i = row_ * n + j;
        rollout_->frames[row_][j].copy_(frames[j]);
        rollout_->starts[row_][j] = e.start;
        if (ground_truth()) label(i, *e.ready, e.map ? &*e.map : nullptr);
        // DAgger's mixture: the teacher's action in place of the learner's draw, where it has one.
        const bool driven = drive > 0.0 && rollout_->aux_known.data_ptr<float>()[i] > 0.0f &&
                            std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < drive;
        if (driven) a = static_cast<int>(rollout_->teacher_actions.data_ptr<std::int64_t>()[i]);
        rollout_->own.data_ptr<float>()[i] = driven ? 0.0f : 1.0f;
        rollout_->actions[row_][j] = a;
        e.transition = static_cast<std::size_t>(i);
      }
      e.start = false;
      e.ready.reset();
      e.link->act(follow::sim::kPaperActions[a].linear, follow::sim::kPaperActions[a].angular, a);
      ++state_.env_steps;
    }
    if (learner_) ++row_;
  }

  // The auxiliary and teacher losses are learnt from the simulator's ground truth
  // (odometry and the person's pose); the policy itself sees frames only.
  bool ground_truth() const {
    return options_.mode == "train" && (options_.config.aux_coef > 0.0f || options_.config.teacher_coef > 0.0f);
  }

  // The labels of rollout entry i (time-major), where the step came with the ground truth.
  void label(std::int64_t i, const follow::node::PolicyStep& step, const follow::sim::ClearanceMap* map) {
    const auto& robot = step.robot;
    const auto& person = step.person;
    rollout_->aux_known.data_ptr<float>()[i] = robot && person ? 1.0f : 0.0f;
    if (!robot || !person) return;
    const auto t = a2c::aux_target(robot->x, robot->y, robot->yaw, person->x, person->y, person->yaw);
    std::copy(t.begin(), t.end(), rollout_->aux_targets.data_ptr<float>() + i * a2c::kAuxTargets);
    const follow::sim::BasePose pose{robot->x, robot->y, robot->yaw};
    const Eigen::Vector3d at(person->x, person->y, 0.0);
    rollout_->teacher_actions.data_ptr<std::int64_t>()[i] =
        map ? follow::sim::safe_oracle_action(pose, at, *map, options_.safe_teacher) : follow::sim::oracle_action(pose, at);
  }

  void update(const torch::Tensor& obs, const a2c::LstmState& s) {
    std::vector<float> bootstrap;
    {
      torch::NoGradGuard no_grad;
      const torch::Tensor v = net_->step(obs, s).value.contiguous();
      bootstrap.assign(v.data_ptr<float>(), v.data_ptr<float>() + v.numel());
    }
    const auto t0 = Clock::now();
    const a2c::UpdateStats st = learner_->update(*rollout_, bootstrap, state_.env_steps);
    updating_ += Clock::now() - t0;
    ++state_.updates;
    row_ = 0;
    const double secs = std::chrono::duration<double>(Clock::now() - t0_).count();
    log_ << state_.updates << "," << state_.env_steps << "," << state_.episodes << "," << st.policy_loss << ","
         << st.value_loss << "," << st.entropy << "," << st.mean_return << "," << st.grad_norm << ","
         << (secs > 0 ? static_cast<double>(state_.env_steps - steps_at_start_) / secs : 0.0) << ","
         << mean_recent().value_or(0.0) << "," << st.aux_loss << "," << st.teacher_loss << ","
         << st.teacher_agreement << "\n";
    if (state_.updates % 20 == 0) log_.flush();
  }

  // Mean accumulated reward of the last (up to 20) episodes that ended.
  std::optional<double> mean_recent() const {
    if (recent_.empty()) return std::nullopt;
    return std::accumulate(recent_.begin(), recent_.end(), 0.0) / static_cast<double>(recent_.size());
  }

  void checkpoint() {
    std::ostringstream rng;
    rng << rng_;
    state_.rng = rng.str();
    const fs::path dir(options_.out);
    a2c::save_checkpoint(*learner_, state_, (dir / "latest.pt").string());
    {  // the counters, readable without LibTorch (the orchestrator resumes its numbering)
      std::ofstream(dir / "latest.json.tmp")
          << "{\"episodes\":" << state_.episodes << ",\"env_steps\":" << state_.env_steps
          << ",\"updates\":" << state_.updates << "}\n";
      fs::rename(dir / "latest.json.tmp", dir / "latest.json");
    }
    a2c::save_policy(learner_->net(), (dir / "policy.pt").string());
    if (recent_.size() >= 10 && *mean_recent() > state_.best_score) {
      state_.best_score = *mean_recent();
      a2c::save_policy(learner_->net(), (dir / "best_policy.pt").string());
    }
    log_.flush();
  }

  Options options_;
  std::mt19937_64 rng_;
  follow::dds::Waiter waiter_;
  std::vector<EnvSlot> envs_;
  a2c::A2CNet net_{nullptr};
  std::unique_ptr<a2c::Learner> learner_;
  std::unique_ptr<follow::node::EpisodeLog> episode_log_;
  std::unique_ptr<a2c::Rollout> rollout_;
  a2c::LstmState lstm_;
  a2c::TrainingState state_;
  std::deque<double> recent_;
  std::int64_t row_ = 0;
  std::uint64_t steps_at_start_ = 0;
  std::ofstream log_;
  Clock::time_point t0_;
  Clock::duration waiting_{}, receiving_{}, acting_{}, updating_{};
  static double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
};

}  // namespace

int main(int argc, char** argv) {
  // LibTorch with glibc's defaults hands big tensors back to the OS and faults them in
  // again on every use (3-8x slower updates): keep them.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  CLI::App app{"a2c_agent: the conv-LSTM actor-critic of the paper, trained by A2C over DDS"};
  Options o;
  std::string transport = "default";
  std::vector<std::string> namespaces;
  std::optional<int> domain;
  int threads = 2;
  app.add_option("--mode", o.mode, "train | eval")->capture_default_str()->check(CLI::IsMember({"train", "eval"}));
  app.add_option("--namespace", namespaces, "ROS namespace of each environment served (default: /)")->delimiter(',');
  app.add_option("--domain", domain, "DDS domain id (default: ROS_DOMAIN_ID or 0)");
  app.add_option("--transport", transport, "default | udp | xml")->capture_default_str();
  app.add_option("--out", o.out, "train: folder for checkpoints, policy files and train_log.csv");
  app.add_option("--policy", o.policy, "eval: the policy file to act with");
  app.add_option("--resume", o.resume, "train: a checkpoint to go on from");
  app.add_option("--episode-log", o.episode_log, "append each finished episode's record (hash, actions) here");
  bool check = false;
  app.add_flag("--check", check, "eval: load the policy file, say what it holds, and exit");
  std::string export_half;
  app.add_option("--export-half", export_half,
                 "eval: write the --policy file again with 16-bit weights (half the size) here, and exit");
  app.add_flag("--sample", o.sample, "eval: sample actions instead of taking the most likely");
  app.add_option("--seed", o.seed, "initial weights and action sampling")->capture_default_str();
  app.add_option("--checkpoint-every", o.checkpoint_every, "episodes between checkpoints")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("--rollout", o.config.rollout, "steps per environment between updates")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  app.add_option("--lr", o.config.learning_rate, "Adam learning rate")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--gamma", o.config.gamma, "discount")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  app.add_option("--entropy", o.config.entropy_coef, "entropy bonus")->capture_default_str()->check(CLI::Range(0.0, 10.0));
  app.add_option("--value-coef", o.config.value_coef, "value loss weight")->capture_default_str()->check(CLI::Range(0.0, 100.0));
  app.add_option("--max-grad-norm", o.config.max_grad_norm, "gradient norm clip")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--reward-scale", o.config.reward_scale, "rewards are multiplied by this for learning")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--reward-floor", o.config.reward_floor, "learning only: Eq. 1 rewards below this count as this (default: none)");
  app.add_option("--collision-penalty", o.config.collision_penalty,
                 "learning only: subtracted on the last step of an episode a collision ended")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--critic-warmup", o.config.critic_warmup,
                 "the first N updates train the critic head alone (for a fine-tune on a new task)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  app.add_option("--aux-coef", o.config.aux_coef,
                 "learning only: weight of an auxiliary loss predicting the person's relative pose from "
                 "the frames (0: none, the paper's)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--teacher-coef", o.config.teacher_coef,
                 "learning only: weight of a cross-entropy to the oracle follower's action on the ground truth, "
                 "at the steps the agent visits (0: none, the paper's)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  std::vector<std::uint64_t> decay;
  app.add_option("--teacher-decay", decay,
                 "learning only: START END, environment steps over which the teacher's weight falls "
                 "linearly to 0 (default: constant)")
      ->expected(2)
      ->check(CLI::NonNegativeNumber);
  app.add_option("--pg-coef", o.config.pg_coef,
                 "weight of the policy-gradient term (1: the paper's; 0 with a teacher: imitation alone)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  std::vector<double> drive;
  app.add_option("--teacher-drive", drive,
                 "learning only: P END, the probability that the teacher's action is taken in place of the "
                 "learner's, falling linearly from P to 0 at END environment steps (default: never)")
      ->expected(2);
  app.add_option("--teacher-world", o.teacher_worlds,
                 "learning only: the world file of each environment (one for all, or one per namespace); the "
                 "teacher then keeps clear of its walls and obstacles")
      ->delimiter(',')
      ->check(CLI::ExistingFile);
  app.add_option("--teacher-clearance", o.safe_teacher.clearance,
                 "m from the robot's centre the teacher keeps from walls and obstacles")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 5.0));
  app.add_option("--threads", threads, "LibTorch threads")->capture_default_str()->check(CLI::Range(1, 64));
  CLI11_PARSE(app, argc, argv);
  if (!decay.empty()) {
    if (decay[1] <= decay[0]) {
      std::fprintf(stderr, "a2c_agent: --teacher-decay %ju %ju: END must be past START\n",
                   static_cast<std::uintmax_t>(decay[0]), static_cast<std::uintmax_t>(decay[1]));
      return 2;
    }
    o.config.teacher_decay_start = decay[0];
    o.config.teacher_decay_end = decay[1];
  }
  if (!drive.empty()) {
    if (!(drive[0] >= 0.0 && drive[0] <= 1.0) || !(drive[1] >= 1.0 && drive[1] <= 1e12)) {
      std::fprintf(stderr, "a2c_agent: --teacher-drive %g %g: P must be in [0, 1] and END at least 1 step\n", drive[0],
                   drive[1]);
      return 2;
    }
    o.config.teacher_drive = drive[0];
    o.config.teacher_drive_end = static_cast<std::uint64_t>(drive[1]);
  }
  if ((o.config.teacher_drive > 0.0 || o.config.pg_coef == 0.0f) && o.config.teacher_coef <= 0.0f) {
    std::fprintf(stderr, "a2c_agent: %s needs a teacher (--teacher-coef > 0)\n",
                 o.config.teacher_drive > 0.0 ? "--teacher-drive" : "--pg-coef 0");
    return 2;
  }
  if (namespaces.empty()) namespaces.push_back("/");
  if (o.mode == "eval" && o.policy.empty()) {
    std::fprintf(stderr, "a2c_agent: --mode eval needs --policy FILE\n");
    return 2;
  }
  if (o.mode == "train" && o.out.empty()) {
    std::fprintf(stderr, "a2c_agent: --mode train needs --out DIR\n");
    return 2;
  }
  if (check || !export_half.empty()) {
    try {
      auto net = follow::a2c::load_policy(o.policy);
      std::printf("%s: %s\n", o.policy.c_str(), net->describe().c_str());
      if (!export_half.empty()) {
        follow::a2c::save_policy(net, export_half, true);
        std::printf("%s: %ju bytes, 16-bit weights\n", export_half.c_str(),
                    static_cast<std::uintmax_t>(std::filesystem::file_size(export_half)));
      }
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "a2c_agent: %s\n", e.what());
      return 1;
    }
  }
  try {
    torch::set_num_threads(threads);
    follow::dds::ParticipantOptions participant;
    participant.name = "a2c_agent";
    participant.domain_id = domain;
    participant.transport = follow::dds::parse_transport_profile(transport);
    follow::node::install_shutdown_handlers();
    follow::dds::Participant p(participant);
    Agent agent(p, namespaces, o);
    return agent.spin();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "a2c_agent: %s\n", e.what());
    return 1;
  }
}
