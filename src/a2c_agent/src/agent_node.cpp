// a2c_agent: the learned policy over DDS, for one environment or several
// (--namespace /env0,/env1,...).
//   train: batched A2C. Each step waits for the next frame of every environment, runs one
//          batched forward pass, samples the actions and publishes them; every T steps the
//          rollout goes to the learner. By default the environments wait for each update,
//          as the paper's A2C does; with --overlap-update the update runs on its own thread
//          while the next rollout is collected with the weights before it (the acting
//          policy lags the learner by one update). Checkpoints (weights, optimizer,
//          counters) go to --out atomically every K episodes and at exit, with the policy
//          file beside them.
//   eval:  loads a policy file and acts greedily (unless --sample) in one forward pass for
//          every environment of a group that is waiting, under InferenceMode. All of them
//          are one group unless --act-groups splits them into groups that take turns, one
//          group's environments simulating while another's are inferred.
// The LSTM state of an environment is reset at the first step of each of its episodes.
// Every draw (a sampled action, the teacher taking over) comes from a stream of that
// episode's own, seeded from the RESET's seed and the episode's index: an episode draws
// the same numbers whichever environment runs it and whatever runs beside it.
#include <chrono>
#include <functional>
#include <cstdio>
#include <cstring>
#include <array>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numeric>
#include <optional>

#include "agent_node.hpp"
#include "train_log.hpp"
#include "update_worker.hpp"

#include "a2c_agent/a2c.hpp"
#include "a2c_agent/returns.hpp"
#include "follow_dds/participant.hpp"
#include "follow_dds/waiter.hpp"
#include "follow_node/env_link.hpp"
#include "follow_node/shutdown.hpp"
#include "follow_episode/actions.hpp"
#include "follow_episode/outcome.hpp"
#include "follow_episode/random.hpp"
#include "follow_policies/clearance.hpp"
#include "follow_policies/oracle.hpp"
#include "follow_scenario/pool.hpp"

namespace {

using follow::a2c::Options;
using follow::a2c::UpdateWorker;
namespace fs = std::filesystem;
namespace a2c = follow::a2c;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct EnvSlot {
  std::unique_ptr<follow::node::EnvLink> link;
  std::optional<follow::node::PolicyStep> ready;  // a frame waiting for its action
  std::optional<std::size_t> transition;          // index in the collecting rollout awaiting its reward
  bool start = true;                              // the ready frame starts an episode
  bool awaiting = false;                          // acted on; its next step has not come yet
  std::size_t group = 0;                          // eval: the batch it is inferred in
  Clock::time_point ready_at;                     // when its ready frame came
  double episode_return = 0.0;
  std::optional<follow::policies::ClearanceMap> map;  // its world, for a teacher that keeps clear
  follow::policies::PersonLead lead;                  // where its teacher aims
  std::mt19937_64 actions;  // the running episode's draws of sampled actions...
  std::mt19937_64 drive;    // ...and of the teacher taking over
};

// An evaluating environment's group waits this long for a straggler before the others go on alone.
constexpr auto kBatchWait = std::chrono::milliseconds(20);

// The episode ended with this step, by the robot touching a wall, an obstacle or the person.
bool collision_ended(const follow::node::PolicyStep& step) {
  namespace e = follow::episode;
  return step.status == static_cast<std::uint8_t>(e::Status::kFailure) &&
         e::is_collision(static_cast<e::Cause>(step.cause));
}

class Agent {
 public:
  Agent(follow::dds::Participant& p, const std::vector<std::string>& namespaces, Options o)
      : options_(std::move(o)) {
    safe_teacher_.clearance = options_.training.teacher_clearance;
    for (const auto& ns : namespaces) {
      EnvSlot e;
      e.lead = follow::policies::PersonLead(options_.training.teacher_lead);
      e.link = std::make_unique<follow::node::EnvLink>(p, ns, follow::node::EnvLinkOptions{"policy", ground_truth()});
      e.link->add_to(waiter_);
      envs_.push_back(std::move(e));
    }
    if (!options_.training.teacher_pool.empty())
      teacher_pool_ = std::make_unique<follow::scenario::ScenarioPool>(options_.training.teacher_pool);
    if (!options_.training.teacher_worlds.empty()) {
      auto maps = follow::policies::load_clearance_maps(options_.training.teacher_worlds, envs_.size(), "--teacher-world");
      for (std::size_t k = 0; k < envs_.size(); ++k) envs_[k].map.emplace(std::move(maps[k]));
    }
    const auto n = static_cast<std::int64_t>(envs_.size());
    if (!options_.episode_log.empty()) episode_log_ = std::make_unique<follow::node::EpisodeLog>(options_.episode_log);
    torch::manual_seed(options_.training.seed);
    if (options_.mode == "eval") {
      net_ = a2c::load_policy(options_.policy);
      // One group by default: LibTorch's two threads already take both cores while a batch is
      // inferred, and one batch of every environment costs less a frame than two halves.
      const std::size_t groups = options_.act_groups > 0 ? static_cast<std::size_t>(options_.act_groups) : 1;
      groups_ = std::min(groups, envs_.size());
      for (std::size_t k = 0; k < envs_.size(); ++k) envs_[k].group = k % groups_;
      c10::InferenceMode inference;  // the state is an inference tensor, used under the guard only
      lstm_ = net_->initial_state(n);
    } else {
      a2c::NetConfig net_config;
      net_config.frame_norm = options_.training.frame_norm;
      net_config.prev_action = options_.training.prev_action;
      learner_ = std::make_unique<a2c::Learner>(a2c::A2CNet(net_config), options_.training.a2c);
      if (!learner_->bf16_declined().empty())
        std::fprintf(stderr, "a2c_agent: --bf16-update: %s; the update runs in 32 bits\n",
                     learner_->bf16_declined().c_str());
      if (!options_.training.resume.empty()) {
        state_ = a2c::load_checkpoint(*learner_, options_.training.resume);
        std::fprintf(stderr, "a2c_agent: resumed %s: %llu episodes, %llu steps, %llu updates\n",
                     options_.training.resume.c_str(), static_cast<unsigned long long>(state_.episodes),
                     static_cast<unsigned long long>(state_.env_steps), static_cast<unsigned long long>(state_.updates));
        if (state_.frame_norm != net_config.frame_norm)
          std::fprintf(stderr, "a2c_agent: the checkpoint's network %s each frame; from here on it %s (--frame-norm)\n",
                       state_.frame_norm ? "standardised" : "scaled to [0, 1]",
                       net_config.frame_norm ? "standardises it" : "scales it to [0, 1]");
        steps_at_start_ = state_.env_steps;  // steps/s counts this process's steps
      }
      // Synchronous A2C acts with the learner's own network; otherwise with a copy that
      // takes the learner's weights each time an update is done.
      if (options_.training.synchronous) {
        net_ = learner_->net();
      } else {
        net_ = a2c::A2CNet(learner_->net()->config());
        take_learner_weights();
      }
      const auto& c = net_->config();
      for (auto& r : rollouts_) r = std::make_unique<a2c::Rollout>(options_.training.a2c.rollout, n, c.height, c.width);
      fs::create_directories(options_.out);
      log_ = a2c::open_train_log(fs::path(options_.out) / "train_log.csv");
      lstm_ = net_->initial_state(n);
    }
    std::fprintf(stderr, "a2c_agent: %s, %zu environment(s), %s; %s\n", options_.mode.c_str(), envs_.size(),
                 net_->describe().c_str(), describe_schedule().c_str());
    t0_ = Clock::now();
  }

  int spin() {
    while (!follow::node::shutdown_requested()) {
      const auto t0 = Clock::now();
      waiter_.wait(holding_ ? 1ms : 100ms);
      const auto t1 = Clock::now();
      for (std::size_t k = 0; k < envs_.size(); ++k) {
        for (auto& step : envs_[k].link->poll()) receive(k, std::move(step));
        envs_[k].link->report();
      }
      const auto t2 = Clock::now();
      if (learner_) {
        act_training();
      } else {
        act_evaluating();
      }
      waiting_ += t1 - t0;
      receiving_ += t2 - t1;
      acting_ += Clock::now() - t2;
    }
    if (learner_ && worker_.busy()) finish_update(wait_for_update());
    std::fprintf(stderr, "a2c_agent: %llu steps; %.1f s waiting for the environments, %.1f s taking their messages, "
                 "%.1f s acting (%llu forward passes), %.1f s of updates%s\n",
                 static_cast<unsigned long long>(state_.env_steps), seconds(waiting_), seconds(receiving_),
                 seconds(acting_), static_cast<unsigned long long>(forward_passes_), seconds(updating_),
                 learner_ && !options_.training.synchronous ? " (beside the acting)" : "");
    if (learner_) checkpoint();
    for (auto& e : envs_) e.link->report_stopping();
    return 0;
  }

 private:
  std::string describe_schedule() const {
    if (!learner_)
      return "one forward pass per group of waiting environments, " + std::to_string(groups_) + " group(s)";
    const auto& c = options_.training.a2c;
    std::string s = options_.training.synchronous
                        ? "synchronous A2C (the environments wait for each update)"
                        : "updates beside the acting (the acting policy lags the learner by one update)";
    if (c.lr_decay_end > c.lr_decay_start) {
      char lr[32];
      std::snprintf(lr, sizeof lr, "%g", c.learning_rate);
      s += std::string("; learning rate ") + lr + " to step " + std::to_string(c.lr_decay_start) +
           ", then falling to 0 at step " + std::to_string(c.lr_decay_end);
    }
    if (learner_->config().bf16_update) s += "; the update's forward pass in bfloat16";
    return s;
  }

  a2c::Rollout& rollout() { return *rollouts_[collecting_]; }

  void receive(std::size_t k, follow::node::PolicyStep step) {
    EnvSlot& e = envs_[k];
    e.awaiting = false;
    const auto& c = net_->config();
    if (step.image.height != static_cast<std::uint32_t>(c.height) ||
        step.image.width != static_cast<std::uint32_t>(c.width))
      throw std::runtime_error("frames on " + e.link->ros_namespace() + " are " + std::to_string(step.image.width) +
                               "x" + std::to_string(step.image.height) + ", the policy's network takes " +
                               std::to_string(c.width) + "x" + std::to_string(c.height));
    const bool first = step.step == 0;
    if (e.transition) {
      // The reward of the last action; a first step means that episode was abandoned
      // (a node failed): it ends there with no reward. Training acts only once every
      // environment's step is in, so the action is always in the collecting rollout.
      const std::size_t i = *e.transition;
      if (learner_) {
        const auto& cfg = options_.training.a2c;
        rollout().rewards[i] =
            first ? 0.0f
                  : follow::a2c::learning_reward(step.reward, collision_ended(step), cfg.reward_floor,
                                                 cfg.collision_penalty, cfg.reward_scale);
        rollout().dones[i] = (first || !step.running) ? 1.0f : 0.0f;
      }
      e.transition.reset();
    }
    if (first) {
      e.start = true;
      e.episode_return = 0.0;
      e.actions = follow::episode::component_rng(step.seed, step.episode, "a2c_agent.actions");
      e.drive = follow::episode::component_rng(step.seed, step.episode, "a2c_agent.teacher_drive");
    } else {
      e.episode_return += step.reward;
    }
    if (!step.running) {  // the episode ended here
      if (episode_log_ && step.finished) episode_log_->append(*step.finished);
      ++state_.episodes;
      recent_.push_back(e.episode_return);
      if (recent_.size() > 20) recent_.pop_front();
      if (learner_ && options_.training.checkpoint_every > 0 && state_.episodes % options_.training.checkpoint_every == 0)
        checkpoint_due_ = true;  // written when the learner is next idle
      e.ready.reset();
      return;
    }
    e.ready = std::move(step);
    e.ready_at = Clock::now();
  }

  // The frames of environments `idx` and whether each starts an episode.
  std::pair<torch::Tensor, torch::Tensor> gather(const std::vector<std::int64_t>& idx) {
    const auto& c = net_->config();
    const auto n = static_cast<std::int64_t>(idx.size());
    const std::size_t frame_bytes = static_cast<std::size_t>(c.height * c.width * 3);
    torch::Tensor frames = torch::empty({n, c.height, c.width, 3}, torch::kUInt8);
    torch::Tensor starts = torch::empty({n}, torch::kBool);
    for (std::int64_t j = 0; j < n; ++j) {
      EnvSlot& e = envs_[static_cast<std::size_t>(idx[static_cast<std::size_t>(j)])];
      std::memcpy(frames.data_ptr<std::uint8_t>() + static_cast<std::size_t>(j) * frame_bytes,
                  e.ready->image.rgb.data(), frame_bytes);
      starts.data_ptr<bool>()[j] = e.start;
    }
    return {frames, starts};
  }

  // One forward pass for environments `idx` from their state `s`; their state moves on.
  a2c::StepOutput forward(const std::vector<std::int64_t>& idx, const torch::Tensor& obs, const a2c::LstmState& s) {
    a2c::StepOutput out = net_->step(obs, s);
    a2c::copy_state(lstm_, torch::tensor(idx, torch::kInt64), out.state);
    ++forward_passes_;
    return out;
  }

  a2c::LstmState state_of(const std::vector<std::int64_t>& idx, const torch::Tensor& starts) {
    const torch::Tensor index = torch::tensor(idx, torch::kInt64);
    return a2c::mask_state(a2c::select_state(lstm_, index), starts);
  }

  // Environment k takes action a (and its network's state keeps it, where it takes the last).
  void send(std::size_t k, int a) {
    EnvSlot& e = envs_[k];
    if (lstm_.action.defined()) lstm_.action[static_cast<std::int64_t>(k)].zero_()[a] = 1.0f;
    e.start = false;
    e.ready.reset();
    e.awaiting = true;
    e.link->act(follow::episode::kPaperActions[a].linear, follow::episode::kPaperActions[a].angular, a);
    ++state_.env_steps;
  }

  // Evaluation: a group acts once every environment of it that is in an episode has its
  // frame (or a straggler has kept the others waiting kBatchWait).
  void act_evaluating() {
    holding_ = false;
    const auto now = Clock::now();
    for (std::size_t g = 0; g < groups_; ++g) {
      std::vector<std::int64_t> idx;
      bool straggler = false;
      Clock::time_point oldest = now;
      for (std::size_t k = 0; k < envs_.size(); ++k) {
        if (envs_[k].group != g) continue;
        if (envs_[k].ready) {
          idx.push_back(static_cast<std::int64_t>(k));
          oldest = std::min(oldest, envs_[k].ready_at);
        }
        straggler = straggler || envs_[k].awaiting;
      }
      if (idx.empty()) continue;
      if (straggler && now - oldest < kBatchWait) {
        holding_ = true;
        continue;
      }
      c10::InferenceMode inference;
      auto [frames, starts] = gather(idx);
      const a2c::StepOutput out = forward(idx, a2c::frames_to_input(frames, net_->config()), state_of(idx, starts));
      for (std::size_t j = 0; j < idx.size(); ++j) {
        EnvSlot& e = envs_[static_cast<std::size_t>(idx[j])];
        send(static_cast<std::size_t>(idx[j]),
             a2c::choose_action(out.logits[static_cast<std::int64_t>(j)], !options_.sample, e.actions));
      }
    }
  }

  // Training waits for every environment: one batched step of all.
  void act_training() {
    for (const auto& e : envs_)
      if (!e.ready) return;
    std::vector<std::int64_t> idx(envs_.size());
    std::iota(idx.begin(), idx.end(), 0);
    auto [frames, starts] = gather(idx);
    const a2c::LstmState s = state_of(idx, starts);
    if (row_ == rollout().steps) end_rollout(frames, starts);
    if (row_ == 0)
      rollout().initial = {s.h.detach().clone(), s.c.detach().clone(),
                           s.action.defined() ? s.action.clone() : torch::Tensor()};
    a2c::StepOutput out;
    {
      torch::NoGradGuard no_grad;
      out = forward(idx, a2c::frames_to_input(frames, net_->config()), s);
    }
    const auto n = static_cast<std::int64_t>(envs_.size());
    const double drive = a2c::teacher_drive_probability(options_.training.a2c, state_.env_steps);
    a2c::Rollout& r = rollout();
    for (std::int64_t j = 0; j < n; ++j) {
      EnvSlot& e = envs_[static_cast<std::size_t>(j)];
      int a = a2c::choose_action(out.logits[j], false, e.actions);
      const std::int64_t i = row_ * n + j;
      r.frames[row_][j].copy_(frames[j]);
      r.starts[row_][j] = e.start;
      if (ground_truth()) label(r, i, *e.ready, teacher_map(e), e.lead);
      // DAgger's mixture: the teacher's action in place of the learner's draw, where it has one.
      const bool driven = drive > 0.0 && r.aux_known.data_ptr<float>()[i] > 0.0f &&
                          follow::episode::uniform(e.drive, 0.0, 1.0) < drive;
      if (driven) a = static_cast<int>(r.teacher_actions.data_ptr<std::int64_t>()[i]);
      r.own.data_ptr<float>()[i] = driven ? 0.0f : 1.0f;
      r.actions[row_][j] = a;
      e.transition = static_cast<std::size_t>(i);
      send(static_cast<std::size_t>(j), a);
    }
    ++row_;
  }

  // The auxiliary and teacher losses are learnt from the simulator's ground truth
  // (odometry and the person's pose); the policy itself sees frames only.
  bool ground_truth() const {
    return options_.mode == "train" && (options_.training.a2c.aux_coef > 0.0f || options_.training.a2c.teacher_coef > 0.0f);
  }

  // The world the safe teacher keeps clear of in this step: the environment's own, or
  // that of the pool scenario its episode plays (each read once); none for the plain oracle.
  const follow::policies::ClearanceMap* teacher_map(const EnvSlot& e) {
    if (!teacher_pool_) return e.map ? &*e.map : nullptr;
    const std::string& name = e.ready->scenario;
    auto it = pool_maps_.find(name);
    if (it == pool_maps_.end())  // get() throws, naming the pool, for a scenario it does not list
      it = pool_maps_.emplace(name, follow::policies::ClearanceMap(teacher_pool_->get(name).world)).first;
    return &it->second;
  }

  // The labels of rollout entry i (time-major), where the step came with the ground truth.
  void label(a2c::Rollout& r, std::int64_t i, const follow::node::PolicyStep& step,
             const follow::policies::ClearanceMap* map, follow::policies::PersonLead& lead) {
    const auto& robot = step.robot;
    const auto& person = step.person;
    r.aux_known.data_ptr<float>()[i] = robot && person ? 1.0f : 0.0f;
    if (!robot || !person) return;
    const auto t = a2c::aux_target(robot->x, robot->y, robot->yaw, person->x, person->y, person->yaw);
    std::copy(t.begin(), t.end(), r.aux_targets.data_ptr<float>() + i * a2c::kAuxTargets);
    const Eigen::Vector3d at =
        lead(static_cast<double>(step.time_ns) * 1e-9, *robot, Eigen::Vector3d(person->x, person->y, 0.0), step.step == 0);
    r.teacher_actions.data_ptr<std::int64_t>()[i] = map ? follow::policies::safe_oracle_action(*robot, at, *map, safe_teacher_)
                                                        : follow::policies::oracle_action(*robot, at);
  }

  // The collecting rollout is full: `frames` (whose starts are `starts`) follow its last
  // step. It goes to the learner, and the next rollout is collected in the other buffer.
  void end_rollout(const torch::Tensor& frames, const torch::Tensor& starts) {
    a2c::Rollout& r = rollout();
    r.last_frames.copy_(frames);
    r.last_starts.copy_(starts);
    if (worker_.busy()) {  // the update before: its weights act on the next rollout
      finish_update(wait_for_update());
      take_learner_weights();
    }
    if (checkpoint_due_) checkpoint();  // the learner is idle here
    const std::uint64_t env_steps = state_.env_steps;
    worker_.start([this, &r, env_steps] { return learner_->update(r, {}, env_steps); });
    if (options_.training.synchronous) {
      finish_update(wait_for_update());
      if (checkpoint_due_) checkpoint();
    }
    collecting_ ^= 1;
    row_ = 0;
  }

  // The update's end, with every environment's heartbeat going on meanwhile.
  UpdateWorker::Result wait_for_update() {
    return worker_.wait([this] {
      for (auto& e : envs_) e.link->report();
    });
  }

  void take_learner_weights() {
    if (options_.training.synchronous) return;  // one network
    torch::NoGradGuard no_grad;
    const auto from = learner_->net()->parameters();
    auto to = net_->parameters();
    for (std::size_t i = 0; i < to.size(); ++i) to[i].copy_(from[i]);
  }

  void finish_update(const UpdateWorker::Result& result) {
    const a2c::UpdateStats& st = result.stats;
    updating_ += result.took;
    ++state_.updates;
    const double secs = std::chrono::duration<double>(Clock::now() - t0_).count();
    a2c::write_train_log_row(log_, state_, st,
                             secs > 0 ? static_cast<double>(state_.env_steps - steps_at_start_) / secs : 0.0,
                             mean_recent().value_or(0.0));
    if (state_.updates % 20 == 0) log_.flush();
  }

  // Mean accumulated reward of the last (up to 20) episodes that ended.
  std::optional<double> mean_recent() const {
    if (recent_.empty()) return std::nullopt;
    return std::accumulate(recent_.begin(), recent_.end(), 0.0) / static_cast<double>(recent_.size());
  }

  // Only while no update runs.
  void checkpoint() {
    checkpoint_due_ = false;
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
  follow::policies::SafeTeacherOptions safe_teacher_;  // the clearance of options_.training
  follow::dds::Waiter waiter_;
  std::vector<EnvSlot> envs_;
  std::unique_ptr<follow::scenario::ScenarioPool> teacher_pool_;
  std::map<std::string, follow::policies::ClearanceMap> pool_maps_;  // by scenario name
  a2c::A2CNet net_{nullptr};  // the network that acts
  std::unique_ptr<a2c::Learner> learner_;
  std::unique_ptr<follow::node::EpisodeLog> episode_log_;
  std::array<std::unique_ptr<a2c::Rollout>, 2> rollouts_;  // one collecting, one the learner may be reading
  std::size_t collecting_ = 0;
  a2c::LstmState lstm_;
  a2c::TrainingState state_;
  std::deque<double> recent_;
  std::int64_t row_ = 0;
  std::uint64_t steps_at_start_ = 0;
  std::size_t groups_ = 1;
  bool holding_ = false;  // an evaluating group waits for a straggler
  bool checkpoint_due_ = false;
  std::uint64_t forward_passes_ = 0;
  std::ofstream log_;
  Clock::time_point t0_;
  Clock::duration waiting_{}, receiving_{}, acting_{}, updating_{};
  UpdateWorker worker_;  // last: joined before the rest goes
  static double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
};

}  // namespace

namespace follow::a2c {

int run_agent(dds::Participant& participant, const std::vector<std::string>& namespaces, const Options& options) {
  Agent agent(participant, namespaces, options);
  return agent.spin();
}

}  // namespace follow::a2c
