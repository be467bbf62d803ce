#include "a2c_agent/a2c.hpp"

#include <ATen/autocast_mode.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "a2c_agent/returns.hpp"
#include "follow_episode/random.hpp"

namespace follow::a2c {

namespace {
// Format 1: the paper's input, frames in [0, 1]. Format 2 adds "frame_norm" (each frame
// standardised); format 3 adds "prev_action" (the LSTM takes the previous action) and
// always holds "frame_norm". A file is written at the lowest format that says what it
// holds, so every file an older build wrote still reads, and an older build refuses a file
// it would feed other inputs.
constexpr std::int64_t kPolicyFormat = 1;
constexpr std::int64_t kFrameNormFormat = 2;
constexpr std::int64_t kPrevActionFormat = 3;
// value_norm: how far the returns' statistics move toward each update's (about the last 50
// updates count), and the least variance they keep (rewards scaled by 0.1 give returns of
// tens).
constexpr double kReturnStatsRate = 0.02;
constexpr double kMinReturnVar = 1e-4;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

torch::Tensor config_tensor(const NetConfig& c) {
  return torch::tensor({c.height, c.width, c.conv_channels, c.conv_layers, c.hidden, c.actions}, torch::kInt64);
}

NetConfig config_from(const torch::Tensor& t, const std::string& path) {
  if (t.dim() != 1 || t.numel() != 6 || t.scalar_type() != torch::kInt64)
    fail(path, "the network configuration is not 6 integers");
  const auto* v = t.data_ptr<std::int64_t>();
  for (int i = 0; i < 6; ++i)
    if (v[i] <= 0 || v[i] > 100000) fail(path, "the network configuration holds " + std::to_string(v[i]));
  return NetConfig{v[0], v[1], v[2], v[3], v[4], v[5]};
}

// Reads the net's weights from `archive`, refusing any parameter whose shape differs
// from the one the configuration gives (Module::load would resize it silently).
void load_net(A2CNet& net, torch::serialize::InputArchive& archive, const std::string& path) {
  std::vector<std::pair<std::string, std::vector<std::int64_t>>> shapes;
  for (const auto& p : net->named_parameters()) shapes.emplace_back(p.key(), p.value().sizes().vec());
  net->load(archive);
  const auto after = net->named_parameters();
  for (const auto& [name, shape] : shapes) {
    const auto& now = after[name].sizes().vec();
    if (now != shape) {
      std::ostringstream s;
      s << "parameter " << name << " has shape " << after[name].sizes() << ", the network needs "
        << c10::IntArrayRef(shape);
      fail(path, s.str());
    }
  }
}

void write_atomically(torch::serialize::OutputArchive& archive, const std::string& path) {
  const std::string tmp = path + ".tmp";
  archive.save_to(tmp);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail(path, "cannot rename " + tmp + " into place: " + ec.message());
}

torch::serialize::InputArchive open_archive(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) fail(path, "no such file");
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path);
  } catch (const c10::Error& e) {
    fail(path, "not a policy or checkpoint file (" + first_line(e.what_without_backtrace()) + ")");
  }
  return archive;
}

// A loaded Adam state carries the learning rate of the run that saved it: set this run's.
void take_learning_rate(torch::optim::Adam& optimizer, double lr) {
  for (auto& group : optimizer.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
}

// LibTorch's CPU autocast to bfloat16 for the guard's scope, on this thread, as Python's
// torch.autocast("cpu") enters and leaves it; nothing where `on` is false.
class CpuAutocast {
 public:
  explicit CpuAutocast(bool on) : on_(on) {
    if (!on_) return;
    was_enabled_ = at::autocast::is_cpu_enabled();
    was_dtype_ = at::autocast::get_autocast_cpu_dtype();
    at::autocast::set_cpu_enabled(true);
    at::autocast::set_autocast_cpu_dtype(at::kBFloat16);
    at::autocast::increment_nesting();
  }
  ~CpuAutocast() {
    if (!on_) return;
    if (at::autocast::decrement_nesting() == 0) at::autocast::clear_cache();
    at::autocast::set_cpu_enabled(was_enabled_);
    at::autocast::set_autocast_cpu_dtype(was_dtype_);
  }
  CpuAutocast(const CpuAutocast&) = delete;
  CpuAutocast& operator=(const CpuAutocast&) = delete;

 private:
  bool on_;
  bool was_enabled_ = false;
  at::ScalarType was_dtype_ = at::kBFloat16;
};

// Mean of `x` over the steps where `known` is 1 (weighted by it, where it holds weights); 0
// where none is.
torch::Tensor masked_mean(const torch::Tensor& x, const torch::Tensor& known) {
  return (x * known).sum() / known.sum().clamp_min(1e-6);  // `known` may hold weights below 1
}

torch::Tensor read_tensor(torch::serialize::InputArchive& archive, const std::string& key, const std::string& path) {
  torch::Tensor t;
  if (!archive.try_read(key, t)) fail(path, "no '" + key + "' in it (not a policy file of this version?)");
  return t;
}

void write_net_header(torch::serialize::OutputArchive& archive, const NetConfig& c) {
  const std::int64_t format = c.prev_action ? kPrevActionFormat : c.frame_norm ? kFrameNormFormat : kPolicyFormat;
  archive.write("follow_policy_format", torch::tensor(format));
  archive.write("net_config", config_tensor(c));
  if (format >= kFrameNormFormat) archive.write("frame_norm", torch::tensor(std::int64_t{c.frame_norm ? 1 : 0}));
  if (format >= kPrevActionFormat) archive.write("prev_action", torch::tensor(std::int64_t{1}));
}

bool read_switch(torch::serialize::InputArchive& archive, const std::string& key, const std::string& path) {
  const torch::Tensor n = read_tensor(archive, key, path);
  if (n.numel() != 1 || n.scalar_type() != torch::kInt64 || (n.item<std::int64_t>() != 0 && n.item<std::int64_t>() != 1))
    fail(path, key + " is not 0 or 1");
  return n.item<std::int64_t>() == 1;
}

NetConfig read_net_header(torch::serialize::InputArchive& archive, const std::string& path) {
  const torch::Tensor format = read_tensor(archive, "follow_policy_format", path);
  const std::int64_t f = format.numel() == 1 ? format.item<std::int64_t>() : -1;
  if (f < kPolicyFormat || f > kPrevActionFormat)
    fail(path, "policy format " + std::to_string(f) + ", this build reads " + std::to_string(kPolicyFormat) + " to " +
                   std::to_string(kPrevActionFormat));
  NetConfig c = config_from(read_tensor(archive, "net_config", path), path);
  if (f >= kFrameNormFormat) c.frame_norm = read_switch(archive, "frame_norm", path);
  if (f >= kPrevActionFormat) c.prev_action = read_switch(archive, "prev_action", path);
  return c;
}

}  // namespace

Losses a2c_losses(const torch::Tensor& logits, const torch::Tensor& values, const torch::Tensor& actions,
                  const torch::Tensor& returns, const A2CConfig& config, const torch::Tensor& own) {
  const torch::Tensor log_probs = torch::log_softmax(logits, -1);
  const torch::Tensor probs = log_probs.exp();
  const torch::Tensor chosen = log_probs.gather(1, actions.unsqueeze(1)).squeeze(1);
  const torch::Tensor advantage = returns - values;
  Losses l;
  torch::Tensor a = advantage.detach();
  if (config.advantage_norm && a.numel() > 1) a = (a - a.mean()) / (a.std() + 1e-8);
  const torch::Tensor pg = a * chosen;
  l.policy = -(own.defined() ? masked_mean(pg, own) : pg.mean());
  l.value = advantage.pow(2).mean();
  l.entropy = -(probs * log_probs).sum(-1).mean();
  l.total = config.pg_coef * l.policy + config.value_coef * l.value - config.entropy_coef * l.entropy;
  return l;
}

torch::Tensor teacher_loss(const torch::Tensor& logits, const torch::Tensor& teacher_actions,
                           const torch::Tensor& known) {
  return masked_mean(-torch::log_softmax(logits, -1).gather(1, teacher_actions.unsqueeze(1)).squeeze(1), known);
}

Rollout::Rollout(std::int64_t steps_, std::int64_t envs_, std::int64_t height, std::int64_t width)
    : steps(steps_),
      envs(envs_),
      frames(torch::zeros({steps_, envs_, height, width, 3}, torch::kUInt8)),
      starts(torch::zeros({steps_, envs_}, torch::kBool)),
      actions(torch::zeros({steps_, envs_}, torch::kInt64)),
      rewards(static_cast<std::size_t>(steps_ * envs_)),
      dones(static_cast<std::size_t>(steps_ * envs_)),
      aux_targets(torch::zeros({steps_, envs_, kAuxTargets}, torch::kFloat32)),
      aux_known(torch::zeros({steps_, envs_}, torch::kFloat32)),
      teacher_actions(torch::zeros({steps_, envs_}, torch::kInt64)),
      own(torch::ones({steps_, envs_}, torch::kFloat32)),
      last_frames(torch::zeros({envs_, height, width, 3}, torch::kUInt8)),
      last_starts(torch::zeros({envs_}, torch::kBool)) {}

Learner::Learner(A2CNet net, const A2CConfig& config)
    : net_(std::move(net)),
      config_(config),
      optimizer_(net_->parameters(), torch::optim::AdamOptions(config.learning_rate)) {
  if (config_.bf16_update) {
    bf16_declined_ = bf16_unavailable();
    if (!bf16_declined_.empty()) config_.bf16_update = false;
  }
  if (config_.aux_coef > 0.0f) {
    aux_ = torch::nn::Linear(net_->config().hidden, kAuxTargets);
    aux_optimizer_ = std::make_unique<torch::optim::Adam>(aux_->parameters(),
                                                          torch::optim::AdamOptions(config.learning_rate));
  }
}

namespace {
// What is left of a weight that holds until environment step `a` and falls linearly to 0
// at `b`: 1 up to a (and always, where b is not past a), 0 from b on.
double left_of_decay(std::uint64_t a, std::uint64_t b, std::uint64_t env_steps) {
  if (b <= a || env_steps <= a) return 1.0;
  if (env_steps >= b) return 0.0;
  return static_cast<double>(b - env_steps) / static_cast<double>(b - a);
}
}  // namespace

double learning_rate_at(const A2CConfig& config, std::uint64_t env_steps) {
  return config.learning_rate * left_of_decay(config.lr_decay_start, config.lr_decay_end, env_steps);
}

float teacher_weight(const A2CConfig& config, std::uint64_t env_steps) {
  return config.teacher_coef *
         static_cast<float>(left_of_decay(config.teacher_decay_start, config.teacher_decay_end, env_steps));
}

double teacher_drive_probability(const A2CConfig& config, std::uint64_t env_steps) {
  const std::uint64_t end = config.teacher_drive_end;
  if (config.teacher_drive <= 0.0 || env_steps >= end) return 0.0;
  return config.teacher_drive * static_cast<double>(end - env_steps) / static_cast<double>(end);
}

UpdateStats Learner::update(const Rollout& r, const std::vector<float>& bootstrap, std::uint64_t env_steps) {
  const std::int64_t T = r.steps, N = r.envs;
  const auto& c = net_->config();
  net_->train();
  const torch::Tensor obs = frames_to_input(r.frames.reshape({T * N, c.height, c.width, 3}), c);
  LstmState state = r.initial;
  std::vector<torch::Tensor> logits, values, hidden;
  {
    // With bf16_update the products run in bfloat16; what leaves the pass is 32-bit.
    CpuAutocast autocast(config_.bf16_update);
    const torch::Tensor features = net_->encode(obs).reshape({T, N, -1});
    for (std::int64_t t = 0; t < T; ++t) {
      state = mask_state(state, r.starts[t]);
      StepOutput out = net_->recur(features[t], state);
      state = net_->took({out.state.h.to(torch::kFloat32), out.state.c.to(torch::kFloat32)}, r.actions[t]);
      logits.push_back(out.logits.to(torch::kFloat32));
      values.push_back(out.value.to(torch::kFloat32));
      hidden.push_back(state.h);
    }
  }
  // The critic's output stands for mean + sd * output with value_norm (PopArt), for itself
  // without.
  const bool norm = config_.value_norm;
  double mean = norm && stats_.set ? stats_.mean : 0.0, sd = norm && stats_.set ? std::sqrt(stats_.var) : 1.0;
  std::vector<float> own_bootstrap;
  if (bootstrap.empty()) {
    torch::NoGradGuard no_grad;
    const LstmState after = mask_state({state.h.detach(), state.c.detach(), state.action}, r.last_starts);
    const torch::Tensor v = net_->step(frames_to_input(r.last_frames, c), after).value.contiguous();
    own_bootstrap.assign(v.data_ptr<float>(), v.data_ptr<float>() + v.numel());
    for (float& b : own_bootstrap) b = static_cast<float>(mean + sd * b);
  }
  const std::vector<float> returns = n_step_returns(r.rewards, r.dones, bootstrap.empty() ? own_bootstrap : bootstrap,
                                                    config_.gamma, static_cast<std::size_t>(T), static_cast<std::size_t>(N));
  const torch::Tensor R = torch::from_blob(const_cast<float*>(returns.data()), {T * N}, torch::kFloat32).clone();
  if (norm && !stats_.set) {
    // The first update sets the statistics from its own returns and leaves the head: the
    // critic, untrained, then stands for their mean.
    stats_ = {R.mean().item<double>(), std::max(kMinReturnVar, R.var(false).item<double>()), true};
    mean = stats_.mean;
    sd = std::sqrt(stats_.var);
  }
  const torch::Tensor targets = norm ? (R - mean) / sd : R;
  const torch::Tensor all_logits = torch::stack(logits).reshape({T * N, -1});
  // Only a run where the teacher may drive masks the policy gradient (the paper's is a plain mean).
  const torch::Tensor own = config_.teacher_drive > 0.0 ? r.own.reshape({T * N}) : torch::Tensor();
  const Losses l =
      a2c_losses(all_logits, torch::stack(values).reshape({T * N}), r.actions.reshape({T * N}), targets, config_, own);
  optimizer_.zero_grad();
  const torch::Tensor known = r.aux_known.reshape({T * N});
  const torch::Tensor teacher = r.teacher_actions.reshape({T * N});
  const torch::Tensor labels = r.aux_targets.reshape({T * N, kAuxTargets});
  const torch::Tensor near = person_within(labels, config_.teacher_near_distance) * known;
  torch::Tensor total = l.total, aux_loss, imitation;
  const float w_teacher = teacher_weight(config_, env_steps);
  if (config_.teacher_coef > 0.0f) {  // measured to the end of a decay, learnt while its weight lasts
    torch::Tensor weights = known;
    if (config_.teacher_near_weight != 1.0f) weights = weights * (1.0f + (config_.teacher_near_weight - 1.0f) * near);
    if (config_.teacher_aside_weight != 1.0f)
      weights = weights * (1.0f + (config_.teacher_aside_weight - 1.0f) * person_aside(labels, config_.teacher_aside_angle));
    imitation = teacher_loss(all_logits, teacher, weights);
    if (w_teacher > 0.0f) total = total + w_teacher * imitation;
  }
  if (aux_) {
    // Squared error summed over the targets, averaged over the steps that have a label.
    aux_optimizer_->zero_grad();
    const torch::Tensor err = (aux_->forward(torch::stack(hidden).reshape({T * N, -1})) - labels).pow(2).sum(-1);
    aux_loss = masked_mean(err, known);
    total = total + config_.aux_coef * aux_loss;
  }
  if (updates_ < config_.critic_warmup) {
    // The critic head alone: every other gradient is dropped (Adam skips a parameter with
    // none, so its moments do not move it either).
    (config_.value_coef * l.value).backward();
    std::vector<const torch::TensorImpl*> critic;
    for (const auto& p : net_->critic_parameters()) critic.push_back(p.unsafeGetTensorImpl());
    for (auto& p : net_->parameters())
      if (std::find(critic.begin(), critic.end(), p.unsafeGetTensorImpl()) == critic.end()) p.mutable_grad().reset();
  } else {
    total.backward();
  }
  ++updates_;
  UpdateStats s;
  s.grad_norm = torch::nn::utils::clip_grad_norm_(net_->parameters(), config_.max_grad_norm);
  s.learning_rate = learning_rate_at(config_, env_steps);
  take_learning_rate(optimizer_, s.learning_rate);
  optimizer_.step();
  if (norm) {
    // The statistics move toward this update's returns; the head is rescaled so that the
    // values it stands for stay what they were (PopArt's "preserving outputs").
    const double next_mean = (1 - kReturnStatsRate) * mean + kReturnStatsRate * R.mean().item<double>();
    const double second = (1 - kReturnStatsRate) * (stats_.var + mean * mean) +
                          kReturnStatsRate * R.pow(2).mean().item<double>();
    stats_ = {next_mean, std::max(kMinReturnVar, second - next_mean * next_mean), true};
    const double next_sd = std::sqrt(stats_.var);
    torch::NoGradGuard no_grad;
    auto head = net_->critic_parameters();  // weight [1, hidden], bias [1]
    head[0].mul_(sd / next_sd);
    head[1].mul_(sd).add_(mean - next_mean).div_(next_sd);
  }
  if (aux_) {
    if (updates_ > config_.critic_warmup) {
      torch::nn::utils::clip_grad_norm_(aux_->parameters(), config_.max_grad_norm);
      take_learning_rate(*aux_optimizer_, s.learning_rate);
      aux_optimizer_->step();
    }
    s.aux_loss = aux_loss.item<double>();
  }
  if (imitation.defined()) {
    torch::NoGradGuard no_grad;
    s.teacher_loss = imitation.item<double>();
    s.teacher_weight = w_teacher;
    const torch::Tensor agree = (all_logits.argmax(-1) == teacher).to(torch::kFloat32);
    s.teacher_agreement = masked_mean(agree, known).item<double>();
    const double labelled = known.sum().item<double>();
    auto over = [&](const torch::Tensor& where, double& share, double& agreement) {
      const double n = where.sum().item<double>();
      share = labelled > 0 ? n / labelled : 0.0;
      agreement = n > 0 ? (agree * where).sum().item<double>() / n : std::nan("");
    };
    over(near, s.near_share, s.near_agreement);
    over(person_unseen(labels) * known, s.unseen_share, s.unseen_agreement);
  }
  s.policy_loss = l.policy.item<double>();
  s.value_loss = l.value.item<double>();
  s.entropy = l.entropy.item<double>();
  s.mean_return = R.mean().item<double>();
  return s;
}

int choose_action(const torch::Tensor& logits, bool greedy, std::mt19937_64& rng) {
  const torch::Tensor p = torch::softmax(logits.to(torch::kFloat64), -1).contiguous();
  const auto* v = p.data_ptr<double>();
  const int n = static_cast<int>(p.numel());
  if (greedy) {
    int best = 0;
    for (int i = 1; i < n; ++i)
      if (v[i] > v[best]) best = i;
    return best;
  }
  const double u = episode::uniform(rng, 0.0, 1.0);
  double acc = 0.0;
  for (int i = 0; i < n; ++i) {
    acc += v[i];
    if (u < acc) return i;
  }
  return n - 1;
}

void save_policy(A2CNet& net, const std::string& path, bool half) {
  torch::serialize::OutputArchive archive, weights;
  write_net_header(archive, net->config());
  if (half) {
    A2CNet copy(net->config());  // the live network keeps its 32-bit weights
    {
      torch::NoGradGuard no_grad;
      const auto from = net->named_parameters();
      for (auto& p : copy->named_parameters()) p.value().copy_(from[p.key()]);
    }
    copy->to(torch::kHalf);
    copy->save(weights);
    archive.write("weights_half", torch::tensor(std::int64_t{1}));
  } else {
    net->save(weights);
  }
  archive.write("net", weights);
  write_atomically(archive, path);
}

A2CNet load_policy(const std::string& path) {
  auto archive = open_archive(path);
  A2CNet net(read_net_header(archive, path));
  torch::serialize::InputArchive weights;
  if (!archive.try_read("net", weights)) fail(path, "no network weights in it");
  torch::Tensor half;
  const bool is_half = archive.try_read("weights_half", half) && half.numel() == 1 && half.item<std::int64_t>() == 1;
  try {
    if (is_half) net->to(torch::kHalf);  // a tensor loads only into one of its own type
    load_net(net, weights, path);
    if (is_half) net->to(torch::kFloat32);
  } catch (const c10::Error& e) {
    fail(path, "does not match the network (" + first_line(e.what_without_backtrace()) + ")");
  }
  net->eval();
  return net;
}

void save_checkpoint(Learner& learner, const TrainingState& st, const std::string& path) {
  torch::serialize::OutputArchive archive, weights, optim;
  write_net_header(archive, learner.net()->config());
  learner.net()->save(weights);
  archive.write("net", weights);
  learner.optimizer().save(optim);
  archive.write("optimizer", optim);
  if (learner.aux_head()) {
    torch::serialize::OutputArchive aux, aux_optim;
    learner.aux_head()->save(aux);
    archive.write("aux_head", aux);
    learner.aux_optimizer()->save(aux_optim);
    archive.write("aux_optimizer", aux_optim);
  }
  archive.write("counters", torch::tensor({static_cast<std::int64_t>(st.episodes),
                                           static_cast<std::int64_t>(st.env_steps),
                                           static_cast<std::int64_t>(st.updates)},
                                          torch::kInt64));
  archive.write("best_score", torch::tensor(st.best_score, torch::kFloat64));
  const auto& v = learner.value_stats();
  if (v.set) archive.write("value_stats", torch::tensor({v.mean, v.var}, torch::kFloat64));
  write_atomically(archive, path);
}

TrainingState load_checkpoint(Learner& learner, const std::string& path) {
  auto archive = open_archive(path);
  const NetConfig c = read_net_header(archive, path);
  const NetConfig& mine = learner.net()->config();
  if (c.height != mine.height || c.width != mine.width || c.hidden != mine.hidden || c.actions != mine.actions ||
      c.conv_channels != mine.conv_channels || c.conv_layers != mine.conv_layers)
    fail(path, "the checkpoint's network differs from the one being trained");
  if (c.prev_action != mine.prev_action)
    fail(path, std::string("the checkpoint's network ") + (c.prev_action ? "takes" : "does not take") +
                   " the previous action and the one being trained " + (mine.prev_action ? "does" : "does not") +
                   " (--prev-action)");
  torch::serialize::InputArchive weights, optim;
  if (!archive.try_read("net", weights) || !archive.try_read("optimizer", optim))
    fail(path, "not a training checkpoint (no optimizer state; a policy file?)");
  try {
    load_net(learner.net(), weights, path);
    learner.optimizer().load(optim);
    // The moments go on; the learning rate is this run's (the file holds the old run's).
    take_learning_rate(learner.optimizer(), learner.config().learning_rate);
    torch::serialize::InputArchive aux, aux_optim;
    if (learner.aux_head() && archive.try_read("aux_head", aux) && archive.try_read("aux_optimizer", aux_optim)) {
      learner.aux_head()->load(aux);
      learner.aux_optimizer()->load(aux_optim);
      take_learning_rate(*learner.aux_optimizer(), learner.config().learning_rate);
    }
  } catch (const c10::Error& e) {
    fail(path, "does not match the network (" + first_line(e.what_without_backtrace()) + ")");
  }
  const torch::Tensor counters = read_tensor(archive, "counters", path);
  if (counters.numel() != 3) fail(path, "counters are not 3 integers");
  TrainingState st;
  st.frame_norm = c.frame_norm;
  st.episodes = static_cast<std::uint64_t>(counters[0].item<std::int64_t>());
  st.env_steps = static_cast<std::uint64_t>(counters[1].item<std::int64_t>());
  st.updates = static_cast<std::uint64_t>(counters[2].item<std::int64_t>());
  st.best_score = read_tensor(archive, "best_score", path).item<double>();
  torch::Tensor v;
  if (archive.try_read("value_stats", v)) {  // a run with value_norm; older files have none
    if (v.numel() != 2 || !(v[1].item<double>() > 0)) fail(path, "value_stats are not a mean and a positive variance");
    learner.set_value_stats({v[0].item<double>(), v[1].item<double>(), true});
  }
  return st;
}

}  // namespace follow::a2c
