// The network, the A2C losses and update, and the policy and checkpoint files.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include <ATen/autocast_mode.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "a2c_agent/a2c.hpp"

namespace follow::a2c {
namespace {

namespace fs = std::filesystem;

// A small network of the same shape of layers, so tests run in seconds.
NetConfig tiny() { return NetConfig{16, 16, 4, 2, 8, 3}; }

Rollout fixed_rollout(const NetConfig& c, std::int64_t T, std::int64_t N) {
  torch::manual_seed(123);
  Rollout r(T, N, c.height, c.width);
  r.frames = torch::randint(0, 256, {T, N, c.height, c.width, 3}, torch::kInt64).to(torch::kUInt8);
  r.starts[0].fill_(true);
  r.actions = torch::randint(0, 3, {T, N}, torch::kInt64);
  for (std::int64_t i = 0; i < T * N; ++i) r.rewards[static_cast<std::size_t>(i)] = (i % 3 == 0) ? 1.0f : -0.5f;
  r.dones[static_cast<std::size_t>(T * N - 1)] = 1.0f;
  r.initial = {torch::zeros({N, c.hidden}), torch::zeros({N, c.hidden})};
  return r;
}

class A2C : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::set_num_threads(1);
    dir_ = fs::temp_directory_path() / ("a2c_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(A2C, ThePapersNetworkHasTable2sShapes) {
  A2CNet net;  // 128x128x3, 4 convolutions of 32, LSTM 256, 3 + 1 heads
  const auto out = net->step(torch::zeros({2, 3, 128, 128}), net->initial_state(2));
  EXPECT_EQ(out.logits.sizes(), (std::vector<std::int64_t>{2, 3}));
  EXPECT_EQ(out.value.sizes(), (std::vector<std::int64_t>{2}));
  EXPECT_EQ(out.state.h.sizes(), (std::vector<std::int64_t>{2, 256}));
  EXPECT_EQ(net->encode(torch::zeros({1, 3, 128, 128})).size(1), 8 * 8 * 32);
  std::int64_t params = 0;
  for (const auto& p : net->parameters()) params += p.numel();
  // convs 896 + 3 x 9248, LSTM 4 x 256 x (2048 + 256 + 2), heads 771 + 257
  EXPECT_EQ(params, 896 + 3 * 9248 + 4 * 256 * (2048 + 256 + 2) + 771 + 257);
}

TEST_F(A2C, TheForwardPassCostsTheMultiplyAddsOfTable2) {
  // Outputs 64x64, 32x32, 16x16, 8x8 of 32 channels from 3x3 kernels over 3, then 32
  // channels; the LSTM's four gates over the 2048 features and 256 hidden; 3 + 1 heads.
  const double macs = 64 * 64 * 32 * 27.0 + (32 * 32 + 16 * 16 + 8 * 8) * 32 * 288.0 + 1024.0 * (2048 + 256) +
                      256.0 * 4;
  EXPECT_DOUBLE_EQ(forward_flops(NetConfig{}), 2 * macs);
  EXPECT_NEAR(forward_flops(NetConfig{}) / 1e6, 36.6, 0.05);  // paper.md: 18.3 M multiply-adds
  EXPECT_DOUBLE_EQ(first_conv_flops(NetConfig{}), 2 * 64 * 64 * 32 * 27.0);
}

TEST_F(A2C, WithoutABootstrapTheLearnersCriticGivesItFromTheLastFrames) {
  // The critic's value of the frames after the rollout, on the LSTM state its own pass
  // through the rollout reached (reset where an episode starts at them), is what an
  // update without a bootstrap uses: the same weights as with those values handed in.
  const NetConfig c = tiny();
  Rollout r = fixed_rollout(c, 5, 3);
  r.dones[static_cast<std::size_t>(5 * 3 - 1)] = 0.0f;  // the last step bootstraps
  r.last_frames = torch::randint(0, 256, {3, c.height, c.width, 3}, torch::kInt64).to(torch::kUInt8);
  r.last_starts = torch::tensor({false, true, false});
  auto learner_from = [&](std::uint64_t seed) {
    torch::manual_seed(seed);
    return Learner(A2CNet(c), A2CConfig{});
  };
  Learner explicit_one = learner_from(7), own = learner_from(7);
  std::vector<float> values;
  {
    torch::NoGradGuard no_grad;
    auto& net = explicit_one.net();
    LstmState s = r.initial;
    for (std::int64_t t = 0; t < r.steps; ++t)
      s = net->step(frames_to_input(r.frames[t], net->config()), mask_state(s, r.starts[t])).state;
    const torch::Tensor v = net->step(frames_to_input(r.last_frames, net->config()), mask_state(s, r.last_starts)).value;
    values.assign(v.data_ptr<float>(), v.data_ptr<float>() + v.numel());
  }
  const UpdateStats a = explicit_one.update(r, values), b = own.update(r, {});
  EXPECT_NEAR(a.mean_return, b.mean_return, 1e-6);
  const auto pa = explicit_one.net()->parameters(), pb = own.net()->parameters();
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(torch::allclose(pa[i], pb[i], 1e-5, 1e-6)) << i;
}

TEST_F(A2C, LossTermsHaveTheirHandComputedValues) {
  // Uniform policy over 3 actions: log pi = -ln 3 everywhere, entropy ln 3.
  const auto logits = torch::zeros({2, 3});
  const auto values = torch::tensor({1.0f, 2.0f});
  const auto actions = torch::tensor({0, 2}, torch::kInt64);
  const auto returns = torch::tensor({3.0f, 1.0f});  // advantages 2 and -1
  A2CConfig cfg;
  const Losses l = a2c_losses(logits, values, actions, returns, cfg);
  const double ln3 = std::log(3.0);
  EXPECT_NEAR(l.policy.item<double>(), -(2 * -ln3 + -1 * -ln3) / 2, 1e-6);  // ln 3 / 2
  EXPECT_NEAR(l.value.item<double>(), (4.0 + 1.0) / 2, 1e-6);
  EXPECT_NEAR(l.entropy.item<double>(), ln3, 1e-6);
  EXPECT_NEAR(l.total.item<double>(), ln3 / 2 + 0.5 * 2.5 - 0.01 * ln3, 1e-6);
}

TEST_F(A2C, PolicyGradientPushesTowardActionsWithPositiveAdvantage) {
  auto logits = torch::zeros({1, 3}, torch::requires_grad());
  const Losses l = a2c_losses(logits, torch::zeros({1}), torch::tensor({1}, torch::kInt64), torch::tensor({1.0f}),
                              A2CConfig{});
  l.policy.backward();
  // d(-A log softmax_1)/d logit = -A (onehot - p) = (1/3, -2/3, 1/3)
  const auto g = logits.grad();
  EXPECT_NEAR(g[0][0].item<double>(), 1.0 / 3, 1e-6);
  EXPECT_NEAR(g[0][1].item<double>(), -2.0 / 3, 1e-6);
  EXPECT_NEAR(g[0][2].item<double>(), 1.0 / 3, 1e-6);
}

TEST_F(A2C, ATinyModelOverfitsAFixedRollout) {
  torch::manual_seed(1);
  A2CConfig cfg;
  cfg.learning_rate = 3e-3;
  cfg.entropy_coef = 0.0f;
  Learner learner(A2CNet(tiny()), cfg);
  const Rollout r = fixed_rollout(tiny(), 6, 2);
  const std::vector<float> bootstrap = {0.0f, 0.0f};
  const UpdateStats first = learner.update(r, bootstrap);
  UpdateStats last;
  for (int i = 0; i < 300; ++i) last = learner.update(r, bootstrap);
  EXPECT_LT(last.value_loss, 0.02 * first.value_loss) << first.value_loss << " -> " << last.value_loss;
  EXPECT_TRUE(std::isfinite(last.policy_loss));
}

TEST_F(A2C, SameSeedSameRolloutSameWeightsAfterAnUpdate) {
  auto weights_after_update = [] {
    torch::manual_seed(42);
    Learner learner(A2CNet(tiny()), A2CConfig{});
    learner.update(fixed_rollout(tiny(), 4, 3), {0.5f, 0.0f, -0.5f});
    std::vector<torch::Tensor> w;
    for (const auto& p : learner.net()->parameters()) w.push_back(p.detach().clone());
    return w;
  };
  const auto a = weights_after_update(), b = weights_after_update();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(torch::equal(a[i], b[i])) << "parameter " << i;
}

TEST_F(A2C, AResumedCheckpointContinuesExactlyAsTheRunItCameFrom) {
  torch::manual_seed(5);
  const Rollout r = fixed_rollout(tiny(), 4, 2);
  Learner a(A2CNet(tiny()), A2CConfig{});
  a.update(r, {0, 0});
  const std::string path = (dir_ / "latest.pt").string();
  save_checkpoint(a, TrainingState{12, 3456, 1, 800.5}, path);
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  torch::manual_seed(99);  // other initial weights: all must come from the file
  Learner b(A2CNet(tiny()), A2CConfig{});
  const TrainingState st = load_checkpoint(b, path);
  EXPECT_EQ(st.episodes, 12u);
  EXPECT_EQ(st.env_steps, 3456u);
  EXPECT_EQ(st.updates, 1u);
  EXPECT_DOUBLE_EQ(st.best_score, 800.5);
  // The next update (Adam's moments included) gives the same weights in both.
  a.update(r, {0, 0});
  b.update(r, {0, 0});
  const auto pa = a.net()->parameters(), pb = b.net()->parameters();
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(torch::equal(pa[i], pb[i])) << "parameter " << i;
}

TEST_F(A2C, ACriticWarmupMovesTheCriticHeadAloneThenEverything) {
  torch::manual_seed(8);
  const Rollout r = fixed_rollout(tiny(), 4, 2);
  A2CConfig cfg;
  cfg.critic_warmup = 2;
  Learner learner(A2CNet(tiny()), cfg);
  std::vector<const torch::TensorImpl*> critic;
  for (const auto& p : learner.net()->critic_parameters()) critic.push_back(p.unsafeGetTensorImpl());
  ASSERT_EQ(critic.size(), 2u);
  auto snapshot = [&] {
    std::vector<torch::Tensor> w;
    for (const auto& p : learner.net()->parameters()) w.push_back(p.detach().clone());
    return w;
  };
  for (int u = 0; u < 3; ++u) {
    const auto before = snapshot();
    learner.update(r, {0.3f, -0.2f});
    const auto params = learner.net()->parameters();
    std::size_t moved_critic = 0, moved_other = 0;
    for (std::size_t i = 0; i < params.size(); ++i) {
      const bool is_critic = std::find(critic.begin(), critic.end(), params[i].unsafeGetTensorImpl()) != critic.end();
      if (!torch::equal(before[i], params[i])) ++(is_critic ? moved_critic : moved_other);
    }
    EXPECT_EQ(moved_critic, 2u) << "update " << u;
    if (u < 2) EXPECT_EQ(moved_other, 0u) << "update " << u << " is in the warm-up: only the critic head moves";
    else EXPECT_EQ(moved_other, params.size() - 2) << "after the warm-up every parameter moves";
  }
  EXPECT_EQ(learner.updates(), 3);
}

TEST_F(A2C, NormalisedAdvantagesHaveMeanZeroAndUnitDeviationInThePolicyGradient) {
  // Advantages 2 and -1 normalise to 1/sqrt(2) and -1/sqrt(2) (sample deviation); the
  // critic's loss keeps the raw ones.
  const auto logits = torch::zeros({2, 3});
  const auto values = torch::tensor({1.0f, 2.0f});
  const auto actions = torch::tensor({0, 2}, torch::kInt64);
  const auto returns = torch::tensor({3.0f, 1.0f});
  A2CConfig cfg;
  cfg.advantage_norm = true;
  const Losses l = a2c_losses(logits, values, actions, returns, cfg);
  const double ln3 = std::log(3.0), a = 1.0 / std::sqrt(2.0);
  EXPECT_NEAR(l.policy.item<double>(), -(a * -ln3 + -a * -ln3) / 2, 1e-6);  // the mean advantage is 0
  EXPECT_NEAR(l.value.item<double>(), 2.5, 1e-6);
}

TEST_F(A2C, WithValueNormTheCriticLearnsReturnsOfAnyScaleAndStandsForThem) {
  // Returns of about a hundred: the critic head, normalised, starts at their mean and its
  // loss is of the order of 1; without it, the loss is of the returns' square, and Adam's
  // steps of about the learning rate take thousands of updates to reach them (when this
  // was written: 5,831 -> 5,733 over these 60). Its values, denormalised, still
  // bootstrap the returns.
  auto run = [](bool norm, float reward) {
    torch::manual_seed(3);
    A2CConfig cfg;
    cfg.value_norm = norm;
    cfg.learning_rate = 1e-3;
    Learner learner(A2CNet(tiny()), cfg);
    Rollout r = fixed_rollout(tiny(), 6, 2);
    for (auto& x : r.rewards) x = reward;
    std::vector<double> losses;
    for (int i = 0; i < 60; ++i) losses.push_back(learner.update(r, {}).value_loss);
    return std::make_pair(losses, learner.value_stats());
  };
  const auto [plain, plain_stats] = run(false, 20.0f);
  const auto [normed, stats] = run(true, 20.0f);
  std::printf("value loss over 60 updates: plain %.1f -> %.1f, normalised %.3f -> %.3f\n", plain.front(),
              plain.back(), normed.front(), normed.back());
  EXPECT_FALSE(plain_stats.set);
  ASSERT_TRUE(stats.set);
  EXPECT_GT(stats.mean, 50.0) << "returns of 20 a step over up to 6 steps, bootstrapped";
  EXPECT_GT(plain.front(), 1000.0);
  EXPECT_LT(normed.front(), 3.0) << "the first update sets the statistics from its returns";
  EXPECT_LT(normed.back(), 0.8 * normed[10]) << "and the critic then learns them";
  // The head is rescaled as the statistics move: what it stands for changes only by what
  // the update taught it. Scaling every reward scales the statistics alike and leaves the
  // normalised losses alone.
  const auto [scaled, scaled_stats] = run(true, 200.0f);
  EXPECT_NEAR(scaled_stats.mean / stats.mean, 10.0, 0.5);
  EXPECT_NEAR(scaled.back(), normed.back(), 0.05 + 0.2 * normed.back());
}

TEST_F(A2C, CheckpointsKeepTheReturnStatistics) {
  torch::manual_seed(4);
  A2CConfig cfg;
  cfg.value_norm = true;
  Learner a(A2CNet(tiny()), cfg);
  a.update(fixed_rollout(tiny(), 4, 2), {});
  ASSERT_TRUE(a.value_stats().set);
  const std::string path = (dir_ / "latest.pt").string();
  save_checkpoint(a, TrainingState{1, 8, 1, 0.0}, path);
  Learner b(A2CNet(tiny()), cfg);
  load_checkpoint(b, path);
  EXPECT_TRUE(b.value_stats().set);
  EXPECT_DOUBLE_EQ(b.value_stats().mean, a.value_stats().mean);
  EXPECT_DOUBLE_EQ(b.value_stats().var, a.value_stats().var);
  // A run without it writes none, and a learner that loads such a file sets its own later.
  Learner c(A2CNet(tiny()), A2CConfig{});
  c.update(fixed_rollout(tiny(), 4, 2), {0, 0});
  save_checkpoint(c, TrainingState{1, 8, 1, 0.0}, path);
  Learner d(A2CNet(tiny()), cfg);
  load_checkpoint(d, path);
  EXPECT_FALSE(d.value_stats().set);
}

TEST_F(A2C, TheAuxiliaryTargetIsThePersonInTheRobotFrame) {
  // Robot at (1, 1) facing +y; the person 2 m ahead of it, walking toward it.
  const auto t = aux_target(1.0, 1.0, M_PI / 2, 1.0, 3.0, -M_PI / 2);
  EXPECT_NEAR(t[0], 0.5f, 1e-6);  // 2 m ahead, / 4
  EXPECT_NEAR(t[1], 0.0f, 1e-6);
  EXPECT_NEAR(t[2], -1.0f, 1e-6);  // heading toward the robot
  EXPECT_NEAR(t[3], 0.0f, 1e-6);
  // 1 m to the robot's left, walking the way it faces; far positions are clipped at 6 m.
  const auto left = aux_target(0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
  EXPECT_NEAR(left[1], 0.25f, 1e-6);
  EXPECT_NEAR(left[2], 1.0f, 1e-6);
  EXPECT_NEAR(aux_target(0.0, 0.0, 0.0, -20.0, 0.0, 0.0)[0], -1.5f, 1e-6);
}

TEST_F(A2C, ThePersonNearAndOutOfSightAreReadFromTheLabels) {
  // 1 m ahead; 3 m ahead; 1.5 m at 40 degrees to the left (outside the 58-degree view);
  // 5.5 m ahead (beyond the 5 m the judge sees); 1 m behind.
  std::vector<std::array<float, kAuxTargets>> at = {
      aux_target(0, 0, 0, 1.0, 0.0, 0), aux_target(0, 0, 0, 3.0, 0.0, 0),
      aux_target(0, 0, 0, 1.5 * std::cos(0.698), 1.5 * std::sin(0.698), 0), aux_target(0, 0, 0, 5.5, 0.0, 0),
      aux_target(0, 0, 0, -1.0, 0.0, 0)};
  torch::Tensor labels = torch::zeros({5, kAuxTargets});
  for (int i = 0; i < 5; ++i)
    for (int k = 0; k < kAuxTargets; ++k) labels[i][k] = at[i][k];
  EXPECT_TRUE(torch::equal(person_within(labels, 2.0), torch::tensor({1.0f, 0.0f, 1.0f, 0.0f, 1.0f})));
  EXPECT_TRUE(torch::equal(person_within(labels, 3.5), torch::tensor({1.0f, 1.0f, 1.0f, 0.0f, 1.0f})));
  EXPECT_TRUE(torch::equal(person_unseen(labels), torch::tensor({0.0f, 0.0f, 1.0f, 1.0f, 1.0f})));
  EXPECT_TRUE(torch::equal(person_aside(labels, 0.25), torch::tensor({0.0f, 0.0f, 1.0f, 0.0f, 1.0f})));
  EXPECT_TRUE(torch::equal(person_aside(labels, 0.8), torch::tensor({0.0f, 0.0f, 0.0f, 0.0f, 1.0f})));
  // 0.3 rad to the right: aside of 0.25 rad, and in sight.
  const auto right = aux_target(0, 0, 0, 2.0 * std::cos(-0.3), 2.0 * std::sin(-0.3), 0);
  torch::Tensor one = torch::zeros({1, kAuxTargets});
  for (int k = 0; k < kAuxTargets; ++k) one[0][k] = right[k];
  EXPECT_EQ(person_aside(one, 0.25).item<float>(), 1.0f);
  EXPECT_EQ(person_unseen(one).item<float>(), 0.0f);
}

// A rollout whose auxiliary labels depend on the frames (their mean brightness), with
// environment 1's steps unlabelled and holding labels that would blow the loss up.
Rollout labelled_rollout(const NetConfig& c, std::int64_t T, std::int64_t N) {
  Rollout r = fixed_rollout(c, T, N);
  const torch::Tensor brightness = r.frames.to(torch::kFloat32).mean({2, 3, 4}) / 255.0f;  // [T, N]
  r.aux_targets = torch::stack({brightness, -brightness, torch::ones_like(brightness), torch::zeros_like(brightness)}, -1);
  r.aux_known.fill_(1.0f);
  r.aux_known.select(1, 1).fill_(0.0f);
  r.aux_targets.select(1, 1).fill_(1000.0f);
  return r;
}

TEST_F(A2C, ABfloat16UpdateTakesTheSameStepRoughlyAndStillLearns) {
  const Rollout r = labelled_rollout(tiny(), 6, 3);
  const std::vector<float> bootstrap = {0.0f, 0.0f, 0.0f};
  auto learner_with = [](bool bf16) {
    A2CConfig cfg;
    cfg.learning_rate = 3e-3;
    cfg.entropy_coef = 0.0f;
    cfg.teacher_coef = 1.0f;
    cfg.aux_coef = 1.0f;
    cfg.bf16_update = bf16;
    torch::manual_seed(9);
    return Learner(A2CNet(tiny()), cfg);
  };
  if (const std::string why = bf16_unavailable(); !why.empty()) GTEST_SKIP() << why;
  Learner full = learner_with(false), half = learner_with(true);
  ASSERT_TRUE(half.config().bf16_update);
  const UpdateStats a = full.update(r, bootstrap), b = half.update(r, bootstrap);
  // bfloat16 keeps 8 bits of mantissa: the same losses and gradient to a few per cent.
  EXPECT_NEAR(b.value_loss, a.value_loss, 0.03 * a.value_loss);
  EXPECT_NEAR(b.teacher_loss, a.teacher_loss, 0.03 * a.teacher_loss);
  EXPECT_NEAR(b.aux_loss, a.aux_loss, 0.03 * a.aux_loss);
  EXPECT_NEAR(b.grad_norm, a.grad_norm, 0.05 * a.grad_norm);
  EXPECT_FALSE(at::autocast::is_cpu_enabled()) << "the autocast stayed on after the update";
  for (const auto& p : half.net()->parameters()) EXPECT_EQ(p.scalar_type(), torch::kFloat32) << "the weights stay 32-bit";
  // And it learns as the 32-bit update does, to within bfloat16's rounding.
  UpdateStats last, last_full;
  for (int i = 0; i < 200; ++i) {
    last = half.update(r, bootstrap);
    last_full = full.update(r, bootstrap);
  }
  std::printf("after 200 updates, 32-bit / bf16: value loss %.4f / %.4f, aux %.4f / %.4f, teacher %.4f / %.4f\n",
              last_full.value_loss, last.value_loss, last_full.aux_loss, last.aux_loss, last_full.teacher_loss,
              last.teacher_loss);
  EXPECT_LT(last.value_loss, 0.1 * b.value_loss) << b.value_loss << " -> " << last.value_loss;
  EXPECT_LT(last.aux_loss, 0.1 * b.aux_loss) << b.aux_loss << " -> " << last.aux_loss;
  EXPECT_LT(last.teacher_loss, 0.2 * b.teacher_loss) << b.teacher_loss << " -> " << last.teacher_loss;
  EXPECT_NEAR(last.value_loss, last_full.value_loss, 0.1 * last_full.value_loss);
  EXPECT_NEAR(last.aux_loss, last_full.aux_loss, 0.1 * last_full.aux_loss);
  EXPECT_NEAR(last.teacher_loss, last_full.teacher_loss, 0.1 * last_full.teacher_loss);
  EXPECT_GT(last.teacher_agreement, 0.9);
}

TEST(Bfloat16, ItIsUsedOnlyWithTheCpusInstructionsAndNoOneDnnCapBelowThem) {
  EXPECT_EQ(bf16_unavailable(true, "", nullptr), "");
  EXPECT_EQ(bf16_unavailable(true, "ONEDNN_MAX_CPU_ISA", ""), "") << "an empty cap is none";
  for (const char* at_or_above : {"AVX512_CORE_BF16", "avx512_core_amx", "AVX512_CORE_FP16", "ALL", "all"})
    EXPECT_EQ(bf16_unavailable(true, "ONEDNN_MAX_CPU_ISA", at_or_above), "") << at_or_above;
  for (const char* below : {"AVX2", "avx512_core", "AVX512_CORE_VNNI", "SSE41", "AVX2_VNNI"}) {
    const std::string why = bf16_unavailable(true, "DNNL_MAX_CPU_ISA", below);
    EXPECT_NE(why.find(std::string("DNNL_MAX_CPU_ISA=") + below), std::string::npos) << why;
  }
  const std::string no_cpu = bf16_unavailable(false, "", nullptr);
  EXPECT_NE(no_cpu.find("no bfloat16 instructions"), std::string::npos) << no_cpu;
  EXPECT_EQ(bf16_unavailable(false, "ONEDNN_MAX_CPU_ISA", "ALL"), no_cpu) << "a cap adds no instructions";
}

TEST_F(A2C, ALearnerAskedForBfloat16WhereItIsUnavailableUpdatesIn32Bits) {
  const char* was = std::getenv("ONEDNN_MAX_CPU_ISA");
  const std::string kept = was ? was : "";
  ::setenv("ONEDNN_MAX_CPU_ISA", "AVX2", 1);
  const Rollout r = labelled_rollout(tiny(), 6, 3);
  const std::vector<float> bootstrap = {0.0f, 0.0f, 0.0f};
  auto learner_with = [](bool bf16) {
    A2CConfig cfg;
    cfg.teacher_coef = 1.0f;
    cfg.bf16_update = bf16;
    torch::manual_seed(9);
    return Learner(A2CNet(tiny()), cfg);
  };
  Learner asked = learner_with(true), full = learner_with(false);
  if (was) ::setenv("ONEDNN_MAX_CPU_ISA", kept.c_str(), 1); else ::unsetenv("ONEDNN_MAX_CPU_ISA");
  EXPECT_FALSE(asked.config().bf16_update);
  EXPECT_FALSE(asked.bf16_declined().empty()) << "it says why";
  EXPECT_TRUE(full.bf16_declined().empty()) << "nothing declined where nothing was asked";
  const UpdateStats a = asked.update(r, bootstrap), b = full.update(r, bootstrap);
  EXPECT_EQ(a.value_loss, b.value_loss) << "the same 32-bit update, bit for bit";
  EXPECT_EQ(a.teacher_loss, b.teacher_loss);
  EXPECT_EQ(a.grad_norm, b.grad_norm);
}

TEST_F(A2C, TheAuxiliaryHeadLearnsItsLabelsAndShapesTheEncoder) {
  const Rollout r = labelled_rollout(tiny(), 6, 3);
  const std::vector<float> bootstrap = {0.0f, 0.0f, 0.0f};
  A2CConfig cfg;
  cfg.learning_rate = 3e-3;
  cfg.aux_coef = 1.0f;
  torch::manual_seed(4);
  Learner learner(A2CNet(tiny()), cfg);
  ASSERT_TRUE(learner.aux_head());
  const UpdateStats first = learner.update(r, bootstrap);
  EXPECT_LT(first.aux_loss, 100.0) << "the unlabelled environment's labels count";
  UpdateStats last;
  for (int i = 0; i < 200; ++i) last = learner.update(r, bootstrap);
  EXPECT_LT(last.aux_loss, 0.05 * first.aux_loss) << first.aux_loss << " -> " << last.aux_loss;

  // The same update without the auxiliary loss moves the encoder otherwise.
  auto encoder_after_one_update = [&](float coef) {
    A2CConfig c;
    c.aux_coef = coef;
    torch::manual_seed(4);
    Learner l(A2CNet(tiny()), c);
    l.update(r, bootstrap);
    return l.net()->parameters().front().detach().clone();
  };
  EXPECT_FALSE(torch::equal(encoder_after_one_update(0.0f), encoder_after_one_update(1.0f)));
  A2CConfig none;
  Learner plain(A2CNet(tiny()), none);
  EXPECT_FALSE(plain.aux_head());
  EXPECT_EQ(plain.update(r, bootstrap).aux_loss, 0.0);
}

TEST_F(A2C, TheTeacherLossIsTheCrossEntropyOverLabelledStepsOnly) {
  // log_softmax(0, ln 3, 0) = (-ln 5, ln 3 - ln 5, -ln 5).
  const torch::Tensor logits = torch::tensor({0.0f, std::log(3.0f), 0.0f}).repeat({3, 1});
  const torch::Tensor teacher = torch::tensor({1, 0, 2}, torch::kInt64);
  const double l5 = std::log(5.0), l3 = std::log(3.0);
  EXPECT_NEAR(teacher_loss(logits, teacher, torch::ones({3})).item<double>(), (l5 - l3 + 2 * l5) / 3, 1e-5);
  EXPECT_NEAR(teacher_loss(logits, teacher, torch::tensor({1.0f, 0.0f, 0.0f})).item<double>(), l5 - l3, 1e-5);
  EXPECT_EQ(teacher_loss(logits, teacher, torch::zeros({3})).item<double>(), 0.0);
  // Weights in place of 0 and 1: a weighted mean, whatever their scale.
  EXPECT_NEAR(teacher_loss(logits, teacher, torch::tensor({3.0f, 1.0f, 0.0f})).item<double>(), (3 * (l5 - l3) + l5) / 4,
              1e-5);
  EXPECT_NEAR(teacher_loss(logits, teacher, torch::tensor({0.3f, 0.1f, 0.0f})).item<double>(), (3 * (l5 - l3) + l5) / 4,
              1e-5);
}

TEST_F(A2C, ALearnerWithATeacherComesToActAsTheTeacherOnTheFramesItSees) {
  // The teacher turns left on bright frames and right on dark ones; environment 1 is
  // unlabelled and its labels (always forward) must not count.
  Rollout r = labelled_rollout(tiny(), 6, 3);
  const torch::Tensor brightness = r.frames.to(torch::kFloat32).mean({2, 3, 4});
  r.teacher_actions = torch::where(brightness > brightness.median(), 1, 2).to(torch::kInt64);
  r.teacher_actions.select(1, 1).fill_(0);
  const std::vector<float> bootstrap = {0.0f, 0.0f, 0.0f};
  A2CConfig cfg;
  cfg.learning_rate = 3e-3;
  cfg.teacher_coef = 2.0f;
  torch::manual_seed(5);
  Learner learner(A2CNet(tiny()), cfg);
  const UpdateStats first = learner.update(r, bootstrap);
  EXPECT_GT(first.teacher_loss, 0.5);
  UpdateStats last;
  for (int i = 0; i < 200; ++i) last = learner.update(r, bootstrap);
  EXPECT_LT(last.teacher_loss, 0.4 * first.teacher_loss) << first.teacher_loss << " -> " << last.teacher_loss;
  EXPECT_EQ(last.teacher_agreement, 1.0);
  // On the unlabelled environment the policy did not learn the label "forward".
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor obs = frames_to_input(r.frames.select(1, 1), learner.net()->config());
    const torch::Tensor features = learner.net()->encode(obs);
    LstmState s = learner.net()->initial_state(1);
    int forward = 0;
    for (std::int64_t t = 0; t < r.steps; ++t) {
      const StepOutput out = learner.net()->recur(features[t].unsqueeze(0), s);
      s = out.state;
      forward += out.logits[0].argmax().item<std::int64_t>() == 0;
    }
    EXPECT_LT(forward, r.steps) << "the unlabelled environment's teacher actions were learnt";
  }
  A2CConfig none;
  Learner plain(A2CNet(tiny()), none);
  EXPECT_EQ(plain.update(r, bootstrap).teacher_loss, 0.0);
}

TEST_F(A2C, TheTeachersStepsNearThePersonCountAsManyTimesAsTheirWeight) {
  // Environment 0's person is 1 m ahead, environment 2's 3 m ahead (environment 1 unlabelled).
  Rollout r = labelled_rollout(tiny(), 6, 3);
  r.aux_targets.zero_();
  r.aux_targets.select(1, 0).select(1, 0).fill_(0.25f);
  r.aux_targets.select(1, 2).select(1, 0).fill_(0.75f);
  r.teacher_actions.select(1, 0).fill_(1);
  r.teacher_actions.select(1, 2).fill_(2);
  const std::vector<float> bootstrap = {0.0f, 0.0f, 0.0f};
  auto first_update = [&](float weight, const Rollout& rollout, std::vector<torch::Tensor>* after) {
    A2CConfig c;
    c.teacher_coef = 1.0f;
    c.teacher_near_weight = weight;
    torch::manual_seed(8);
    Learner learner(A2CNet(tiny()), c);
    const UpdateStats st = learner.update(rollout, bootstrap);
    if (after)
      for (const auto& p : learner.net()->parameters()) after->push_back(p.detach().clone());
    return st;
  };
  std::vector<torch::Tensor> plain, weighed;
  const UpdateStats one = first_update(1.0f, r, &plain), four = first_update(4.0f, r, &weighed);
  EXPECT_NEAR(one.near_share, 0.5, 1e-9);
  EXPECT_NEAR(one.unseen_share, 0.0, 1e-9);
  EXPECT_TRUE(std::isnan(one.unseen_agreement)) << "no step out of sight: no agreement over them";
  EXPECT_GE(one.near_agreement, 0.0);
  EXPECT_LE(one.near_agreement, 1.0);
  EXPECT_NE(one.teacher_loss, four.teacher_loss);
  bool moved = false;
  for (std::size_t i = 0; i < plain.size(); ++i) moved = moved || !torch::equal(plain[i], weighed[i]);
  EXPECT_TRUE(moved) << "the weight changed no gradient";
  // Where every labelled step is near, the weighted mean is the plain one.
  Rollout all_near = r;
  all_near.aux_targets = r.aux_targets.clone();
  all_near.aux_targets.select(1, 2).select(1, 0).fill_(0.25f);
  EXPECT_NEAR(first_update(4.0f, all_near, nullptr).teacher_loss, first_update(1.0f, all_near, nullptr).teacher_loss,
              1e-6);
}

TEST_F(A2C, TheTeachersStepsAsideOfTheHeadingWeighAsTheirWeightTimesTheNearWeight) {
  // Environment 0's person is 1 m ahead and 1 m to the left (aside, and near); environment
  // 2's 3 m straight ahead (neither); environment 1 unlabelled. Six steps each.
  Rollout r = labelled_rollout(tiny(), 6, 3);
  r.aux_targets.zero_();
  r.aux_targets.select(1, 0).select(1, 0).fill_(0.25f);
  r.aux_targets.select(1, 0).select(1, 1).fill_(0.25f);
  r.aux_targets.select(1, 2).select(1, 0).fill_(0.75f);
  r.teacher_actions.select(1, 0).fill_(1);
  r.teacher_actions.select(1, 2).fill_(0);
  const std::vector<float> bootstrap = {0.0f, 0.0f, 0.0f};
  // The loss is measured before the step, from the same initial weights each time.
  auto loss = [&](float near, float aside, double angle = 0.25) {
    A2CConfig c;
    c.teacher_coef = 1.0f;
    c.teacher_near_weight = near;
    c.teacher_aside_weight = aside;
    c.teacher_aside_angle = angle;
    torch::manual_seed(8);
    Learner learner(A2CNet(tiny()), c);
    return learner.update(r, bootstrap).teacher_loss;
  };
  // L(w) = (w A + B) / (6 w + 6), A and B the two environments' summed cross-entropies.
  const double l1 = loss(1.0f, 1.0f), l4 = loss(1.0f, 4.0f);
  const double a = (30.0 * l4 - 12.0 * l1) / 3.0, b = 12.0 * l1 - a;
  ASSERT_GT(a, 0.0);
  ASSERT_GT(b, 0.0);
  EXPECT_NE(l1, l4) << "the weight changed nothing";
  EXPECT_NEAR(loss(1.0f, 2.0f), (2.0 * a + b) / 18.0, 1e-5) << "not a weighted mean";
  EXPECT_NEAR(loss(3.0f, 4.0f), (12.0 * a + b) / 78.0, 1e-5) << "the near and aside weights do not multiply";
  // A wider angle leaves environment 0 out: every labelled step alike again.
  EXPECT_NEAR(loss(1.0f, 4.0f, 1.0), l1, 1e-6);
}

TEST_F(A2C, ADecayedTeacherWeighsLessAndThenNothing) {
  A2CConfig cfg;
  cfg.teacher_coef = 2.0f;
  EXPECT_EQ(teacher_weight(cfg, 5000000), 2.0f) << "no decay: constant";
  cfg.teacher_decay_start = 1000;
  cfg.teacher_decay_end = 3000;
  EXPECT_EQ(teacher_weight(cfg, 0), 2.0f);
  EXPECT_EQ(teacher_weight(cfg, 1000), 2.0f);
  EXPECT_NEAR(teacher_weight(cfg, 1500), 1.5f, 1e-6);
  EXPECT_NEAR(teacher_weight(cfg, 2999), 0.001f, 1e-6);
  EXPECT_EQ(teacher_weight(cfg, 3000), 0.0f);
  EXPECT_EQ(teacher_weight(cfg, 9000), 0.0f);
  // Past the decay the labels are still measured, but an update is the very update of a
  // learner without a teacher; during the decay it is not.
  const Rollout r = labelled_rollout(tiny(), 6, 3);
  const std::vector<float> bootstrap = {0.0f, 0.0f, 0.0f};
  A2CConfig none = cfg;
  none.teacher_coef = 0.0f;
  auto weights_after_one_update = [&](const A2CConfig& c, std::uint64_t env_steps, UpdateStats* stats) {
    torch::manual_seed(6);
    Learner learner(A2CNet(tiny()), c);
    const UpdateStats st = learner.update(r, bootstrap, env_steps);
    if (stats) *stats = st;
    std::vector<torch::Tensor> w;
    for (const auto& p : learner.net()->parameters()) w.push_back(p.detach().clone());
    return w;
  };
  UpdateStats after, during;
  const auto plain = weights_after_one_update(none, 3000, nullptr);
  const auto decayed = weights_after_one_update(cfg, 3000, &after);
  const auto teaching = weights_after_one_update(cfg, 1500, &during);
  EXPECT_GT(after.teacher_loss, 0.0) << "measured after the decay";
  EXPECT_EQ(after.teacher_weight, 0.0);
  EXPECT_NEAR(during.teacher_weight, 1.5, 1e-6);
  ASSERT_EQ(plain.size(), decayed.size());
  bool same = true, moved = false;
  for (std::size_t i = 0; i < plain.size(); ++i) {
    same = same && torch::equal(plain[i], decayed[i]);
    moved = moved || !torch::equal(plain[i], teaching[i]);
  }
  EXPECT_TRUE(same) << "a decayed teacher still taught";
  EXPECT_TRUE(moved) << "the teacher did not teach during its decay";
}

TEST_F(A2C, ADecayedLearningRateStepsLessAndThenNotAtAll) {
  A2CConfig cfg;
  cfg.learning_rate = 1e-3;
  cfg.aux_coef = 0.5f;
  EXPECT_EQ(learning_rate_at(cfg, 9000000), 1e-3) << "no decay: constant";
  cfg.lr_decay_start = 1000;
  cfg.lr_decay_end = 3000;
  EXPECT_EQ(learning_rate_at(cfg, 1000), 1e-3);
  EXPECT_NEAR(learning_rate_at(cfg, 2500), 2.5e-4, 1e-12);
  EXPECT_EQ(learning_rate_at(cfg, 3000), 0.0);
  EXPECT_EQ(learning_rate_at(cfg, 9000), 0.0);
  // The update steps at the scheduled rate: at 0 no weight moves, the aux head's neither.
  const Rollout r = labelled_rollout(tiny(), 6, 3);
  const std::vector<float> bootstrap = {0.0f, 0.0f, 0.0f};
  auto moved_after_one_update = [&](std::uint64_t env_steps, UpdateStats& st) {
    torch::manual_seed(6);
    Learner learner(A2CNet(tiny()), cfg);
    std::vector<torch::Tensor> before;
    for (const auto& p : learner.net()->parameters()) before.push_back(p.detach().clone());
    st = learner.update(r, bootstrap, env_steps);
    bool moved = false;
    const auto after = learner.net()->parameters();
    for (std::size_t i = 0; i < after.size(); ++i) moved = moved || !torch::equal(before[i], after[i]);
    return moved;
  };
  UpdateStats st;
  EXPECT_TRUE(moved_after_one_update(2000, st));
  EXPECT_NEAR(st.learning_rate, 5e-4, 1e-12);
  EXPECT_FALSE(moved_after_one_update(3000, st)) << "the rate is 0 past the decay";
  EXPECT_EQ(st.learning_rate, 0.0);
}

TEST_F(A2C, TheTeacherDrivesLessAndThenNot) {
  A2CConfig cfg;
  EXPECT_EQ(teacher_drive_probability(cfg, 0), 0.0) << "the paper's: never";
  cfg.teacher_drive = 0.5;
  cfg.teacher_drive_end = 1000;
  EXPECT_EQ(teacher_drive_probability(cfg, 0), 0.5);
  EXPECT_NEAR(teacher_drive_probability(cfg, 500), 0.25, 1e-12);
  EXPECT_NEAR(teacher_drive_probability(cfg, 999), 0.0005, 1e-12);
  EXPECT_EQ(teacher_drive_probability(cfg, 1000), 0.0);
  EXPECT_EQ(teacher_drive_probability(cfg, 5000), 0.0);
}

TEST_F(A2C, StepsTheTeacherDroveAreLeftOutOfThePolicyGradient) {
  // Two steps; the second was the teacher's. The policy term is the first step's alone,
  // the value and entropy terms are both steps'.
  const auto logits = torch::tensor({{0.5f, -1.0f, 0.2f}, {2.0f, 0.0f, -2.0f}});
  const auto values = torch::tensor({1.0f, 2.0f});
  const auto actions = torch::tensor({0, 2}, torch::kInt64);
  const auto returns = torch::tensor({3.0f, -4.0f});
  const A2CConfig cfg;
  const Losses masked = a2c_losses(logits, values, actions, returns, cfg, torch::tensor({1.0f, 0.0f}));
  const Losses first = a2c_losses(logits.slice(0, 0, 1), values.slice(0, 0, 1), actions.slice(0, 0, 1),
                                  returns.slice(0, 0, 1), cfg);
  const Losses both = a2c_losses(logits, values, actions, returns, cfg);
  EXPECT_NEAR(masked.policy.item<double>(), first.policy.item<double>(), 1e-6);
  EXPECT_GT(std::abs(both.policy.item<double>() - first.policy.item<double>()), 0.1) << "the test cannot tell";
  EXPECT_NEAR(masked.value.item<double>(), both.value.item<double>(), 1e-6);
  EXPECT_NEAR(masked.entropy.item<double>(), both.entropy.item<double>(), 1e-6);
  const Losses none = a2c_losses(logits, values, actions, returns, cfg, torch::tensor({0.0f, 0.0f}));
  EXPECT_EQ(none.policy.item<double>(), 0.0) << "a rollout the teacher drove throughout";
}

TEST_F(A2C, WithoutThePolicyGradientTheActorLearnsFromTheTeacherAlone) {
  // With --pg-coef 0 (and no critic term) what an update does cannot depend on the rewards
  // or on which actions were taken: only on the frames and the teacher's labels.
  Rollout r = labelled_rollout(tiny(), 6, 3);
  Rollout other = labelled_rollout(tiny(), 6, 3);
  for (auto& x : other.rewards) x = -3.0f * x + 1.0f;
  other.actions = (other.actions + 1) % 3;
  const std::vector<float> bootstrap = {0.0f, 0.0f, 0.0f};
  auto weights_after_one_update = [&](const Rollout& rollout, float pg) {
    A2CConfig c;
    c.teacher_coef = 1.0f;
    c.value_coef = 0.0f;
    c.pg_coef = pg;
    torch::manual_seed(6);
    Learner learner(A2CNet(tiny()), c);
    learner.update(rollout, bootstrap);
    std::vector<torch::Tensor> w;
    for (const auto& p : learner.net()->parameters()) w.push_back(p.detach().clone());
    return w;
  };
  const auto a = weights_after_one_update(r, 0.0f), b = weights_after_one_update(other, 0.0f);
  const auto a1 = weights_after_one_update(r, 1.0f), b1 = weights_after_one_update(other, 1.0f);
  const auto start = [&] {
    torch::manual_seed(6);
    A2CNet net(tiny());
    std::vector<torch::Tensor> w;
    for (const auto& p : net->parameters()) w.push_back(p.detach().clone());
    return w;
  }();
  bool same = true, differ_with_pg = false, moved = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    same = same && torch::equal(a[i], b[i]);
    differ_with_pg = differ_with_pg || !torch::equal(a1[i], b1[i]);
    moved = moved || !torch::equal(a[i], start[i]);
  }
  EXPECT_TRUE(same) << "rewards or actions moved an imitation-only update";
  EXPECT_TRUE(moved) << "the teacher taught nothing";
  EXPECT_TRUE(differ_with_pg) << "the test cannot tell: with the policy gradient they should differ";
}

TEST_F(A2C, CheckpointsCarryTheAuxiliaryHeadAndLoadEitherWay) {
  const Rollout r = labelled_rollout(tiny(), 4, 2);
  A2CConfig aux;
  aux.aux_coef = 0.5f;
  torch::manual_seed(6);
  Learner a(A2CNet(tiny()), aux);
  a.update(r, {0, 0});
  const std::string with = (dir_ / "with.pt").string(), without = (dir_ / "without.pt").string();
  save_checkpoint(a, TrainingState{}, with);

  torch::manual_seed(60);
  Learner b(A2CNet(tiny()), aux);
  load_checkpoint(b, with);
  EXPECT_TRUE(torch::equal(a.aux_head()->weight, b.aux_head()->weight));
  a.update(r, {0, 0});
  b.update(r, {0, 0});
  EXPECT_TRUE(torch::equal(a.aux_head()->weight, b.aux_head()->weight));
  const auto pa = a.net()->parameters(), pb = b.net()->parameters();
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(torch::equal(pa[i], pb[i])) << "parameter " << i;

  // A learner without the head ignores it in the file; one with it starts it afresh from
  // a checkpoint without one.
  Learner plain(A2CNet(tiny()), A2CConfig{});
  EXPECT_NO_THROW(load_checkpoint(plain, with));
  save_checkpoint(plain, TrainingState{}, without);
  Learner fresh(A2CNet(tiny()), aux);
  EXPECT_NO_THROW(load_checkpoint(fresh, without));
  EXPECT_TRUE(torch::equal(fresh.net()->parameters().front(), plain.net()->parameters().front()));
  EXPECT_GT(fresh.update(r, {0, 0}).aux_loss, 0.0);
}

TEST_F(A2C, AResumedLearnerTakesItsOwnLearningRate) {
  const std::string path = (dir_ / "latest.pt").string();
  Learner a(A2CNet(tiny()), A2CConfig{});
  a.update(fixed_rollout(tiny(), 4, 2), {0, 0});
  save_checkpoint(a, TrainingState{}, path);
  A2CConfig faster;
  faster.learning_rate = 5e-4;
  Learner b(A2CNet(tiny()), faster);
  load_checkpoint(b, path);
  for (auto& group : b.optimizer().param_groups())
    EXPECT_DOUBLE_EQ(static_cast<torch::optim::AdamOptions&>(group.options()).lr(), 5e-4);
}

TEST_F(A2C, PolicyFilesRoundTripAndActGreedily) {
  torch::manual_seed(3);
  A2CNet net(tiny());
  const std::string path = (dir_ / "policy.pt").string();
  save_policy(net, path);
  A2CNet loaded = load_policy(path);
  EXPECT_EQ(loaded->config().hidden, tiny().hidden);
  const auto obs = torch::rand({1, 3, 16, 16});
  torch::NoGradGuard no_grad;
  const auto x = net->step(obs, net->initial_state(1)), y = loaded->step(obs, loaded->initial_state(1));
  EXPECT_TRUE(torch::equal(x.logits, y.logits));
  std::mt19937_64 rng(1);
  EXPECT_EQ(choose_action(torch::tensor({0.1f, 2.0f, -1.0f}), true, rng), 1);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 3000; ++i) ++counts[choose_action(torch::tensor({0.0f, std::log(2.0f), 0.0f}), false, rng)];
  EXPECT_NEAR(counts[1] / 3000.0, 0.5, 0.05);  // softmax(0, ln 2, 0) = (1/4, 1/2, 1/4)
}

TEST_F(A2C, AHalfPrecisionPolicyFileIsSmallerAndActsAlike) {
  torch::manual_seed(4);
  A2CNet net(NetConfig{32, 32, 8, 2, 16, 3});
  const std::string full = (dir_ / "full.pt").string(), half = (dir_ / "half.pt").string();
  save_policy(net, full);
  save_policy(net, half, true);
  EXPECT_LT(fs::file_size(half), fs::file_size(full) * 3 / 4);
  A2CNet loaded = load_policy(half);
  for (const auto& p : loaded->parameters()) ASSERT_EQ(p.scalar_type(), torch::kFloat32);
  for (const auto& p : net->parameters()) ASSERT_EQ(p.scalar_type(), torch::kFloat32);  // the source kept its own
  torch::NoGradGuard no_grad;
  const auto obs = torch::rand({4, 3, 32, 32});
  const auto x = net->step(obs, net->initial_state(4)), y = loaded->step(obs, loaded->initial_state(4));
  EXPECT_LT((x.logits - y.logits).abs().max().item<float>(), 1e-2);
  EXPECT_TRUE(torch::equal(x.logits.argmax(1), y.logits.argmax(1)));
}

TEST_F(A2C, AStandardisedFrameIsTheSameAtAnyBrightnessAndContrast) {
  NetConfig c = tiny();
  c.frame_norm = true;
  torch::manual_seed(5);
  const torch::Tensor bright = torch::randint(40, 240, {2, 16, 16, 3}, torch::kInt64);
  const torch::Tensor dim = bright.div(4, "floor");  // a quarter of the light, quantised again
  const torch::Tensor a = frames_to_input(bright.to(torch::kUInt8), c), b = frames_to_input(dim.to(torch::kUInt8), c);
  ASSERT_EQ(a.sizes(), (std::vector<std::int64_t>{2, 3, 16, 16}));
  EXPECT_LT(a.mean({1, 2, 3}).abs().max().item<float>(), 1e-5);
  EXPECT_NEAR(a.std({1, 2, 3}, false).min().item<float>(), 1.0f, 1e-4);
  EXPECT_LT((a - b).abs().mean().item<float>(), 0.05f) << "a dim frame standardises to the bright one";
  // Scaled to [0, 1], the two differ by their light.
  EXPECT_GT((frames_to_input(bright.to(torch::kUInt8), tiny()) - frames_to_input(dim.to(torch::kUInt8), tiny()))
                .abs()
                .mean()
                .item<float>(),
            0.2f);
  // A flat black frame gives zeros, not the noise of a division by 0.
  const torch::Tensor black = frames_to_input(torch::zeros({1, 16, 16, 3}, torch::kUInt8), c);
  EXPECT_TRUE(torch::equal(black, torch::zeros_like(black)));
}

TEST_F(A2C, PolicyAndCheckpointFilesRecordTheFrameNormalisation) {
  NetConfig c = tiny();
  c.frame_norm = true;
  torch::manual_seed(6);
  A2CNet net(c);
  const std::string path = (dir_ / "policy.pt").string();
  save_policy(net, path, true);
  A2CNet loaded = load_policy(path);
  EXPECT_TRUE(loaded->config().frame_norm);
  A2CNet unnormed(tiny());
  const std::string plain_path = (dir_ / "plain.pt").string();
  save_policy(unnormed, plain_path);
  EXPECT_FALSE(load_policy(plain_path)->config().frame_norm);
  // A run may switch it on for a network trained without: the checkpoint says what it was.
  const std::string ckpt = (dir_ / "latest.pt").string();
  Learner plain(A2CNet(tiny()), A2CConfig{});
  save_checkpoint(plain, TrainingState{}, ckpt);
  Learner normed(A2CNet(c), A2CConfig{});
  EXPECT_FALSE(load_checkpoint(normed, ckpt).frame_norm);
  EXPECT_TRUE(normed.net()->config().frame_norm);
  save_checkpoint(normed, TrainingState{}, ckpt);
  EXPECT_TRUE(load_checkpoint(plain, ckpt).frame_norm);
}

TEST_F(A2C, ThePreviousActionGoesIntoTheLstmAndStartsAtZero) {
  NetConfig c = tiny();
  c.prev_action = true;
  torch::manual_seed(8);
  A2CNet net(c);
  A2CNet plain(tiny());
  // 2 convolutions of 4 channels over 16x16: 4x4x4 = 64 features, and the 3 actions beside them.
  EXPECT_EQ(net->named_parameters()["lstm.weight_ih"].size(1), 64 + 3);
  EXPECT_DOUBLE_EQ(forward_flops(c) - forward_flops(tiny()), 2.0 * 3 * 4 * 8);
  torch::NoGradGuard no_grad;
  const LstmState zero = net->initial_state(2);
  ASSERT_TRUE(zero.action.defined());
  EXPECT_TRUE(torch::equal(zero.action, torch::zeros({2, 3})));
  EXPECT_FALSE(plain->initial_state(2).action.defined());
  const auto obs = torch::rand({2, 3, 16, 16});
  const StepOutput first = net->step(obs, zero);
  EXPECT_FALSE(first.state.action.defined()) << "the caller records the action it takes";
  EXPECT_THROW(net->step(obs, first.state), c10::Error);
  const LstmState left = net->took(first.state, torch::tensor({1, 1}, torch::kInt64));
  const LstmState right = net->took(first.state, torch::tensor({2, 0}, torch::kInt64));
  EXPECT_TRUE(torch::equal(right.action, torch::tensor({{0.0f, 0.0f, 1.0f}, {1.0f, 0.0f, 0.0f}})));
  EXPECT_TRUE(torch::equal(left.h, first.state.h));
  // The same frame after another action: other logits.
  EXPECT_FALSE(torch::allclose(net->step(obs, left).logits, net->step(obs, right).logits));
  // An episode's start forgets the action with the rest of the state.
  const LstmState reset = mask_state(right, torch::tensor({true, false}));
  EXPECT_TRUE(torch::equal(reset.action, torch::tensor({{0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}})));
  // Rows selected and copied back keep their actions.
  LstmState all = net->initial_state(3);
  copy_state(all, torch::tensor({2}, torch::kInt64), select_state(right, torch::tensor({0}, torch::kInt64)));
  EXPECT_TRUE(torch::equal(all.action[2], torch::tensor({0.0f, 0.0f, 1.0f})));
  EXPECT_TRUE(torch::equal(all.h[2], right.h[0]));
  // A network without the input ignores what is taken.
  EXPECT_FALSE(plain->took(plain->initial_state(2), torch::tensor({1, 2}, torch::kInt64)).action.defined());
  EXPECT_NE(net->describe().find("previous action"), std::string::npos) << net->describe();
}

TEST_F(A2C, TheLearnerFeedsEachStepTheActionTakenBeforeIt) {
  // The learner's own bootstrap, from its pass through the rollout, equals the one a caller
  // gets by stepping the frames with each step's action taken in: the same update.
  NetConfig c = tiny();
  c.prev_action = true;
  Rollout r = fixed_rollout(c, 5, 3);
  r.initial.action = torch::one_hot(torch::tensor({0, 1, 2}, torch::kInt64), 3).to(torch::kFloat32);
  r.dones[static_cast<std::size_t>(5 * 3 - 1)] = 0.0f;
  r.starts[0].fill_(false);
  r.starts[3][1] = true;
  r.last_frames = torch::randint(0, 256, {3, c.height, c.width, 3}, torch::kInt64).to(torch::kUInt8);
  auto learner_from = [&](std::uint64_t seed) {
    torch::manual_seed(seed);
    return Learner(A2CNet(c), A2CConfig{});
  };
  Learner explicit_one = learner_from(9), own = learner_from(9), wrong = learner_from(9);
  auto bootstrap = [&](Learner& l, bool with_actions) {
    torch::NoGradGuard no_grad;
    auto& net = l.net();
    LstmState s = r.initial;
    for (std::int64_t t = 0; t < r.steps; ++t) {
      s = net->step(frames_to_input(r.frames[t], net->config()), mask_state(s, r.starts[t])).state;
      s = net->took(s, with_actions ? r.actions[t] : torch::zeros({3}, torch::kInt64));
    }
    const torch::Tensor v = net->step(frames_to_input(r.last_frames, net->config()), mask_state(s, r.last_starts)).value;
    return std::vector<float>(v.data_ptr<float>(), v.data_ptr<float>() + v.numel());
  };
  const std::vector<float> right = bootstrap(explicit_one, true), other = bootstrap(wrong, false);
  ASSERT_NE(right, other) << "the actions make a difference to the values";
  const UpdateStats a = explicit_one.update(r, right), b = own.update(r, {});
  EXPECT_NEAR(a.mean_return, b.mean_return, 1e-6);
  const auto pa = explicit_one.net()->parameters(), pb = own.net()->parameters();
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(torch::allclose(pa[i], pb[i], 1e-5, 1e-6)) << i;
  // The update reaches the LSTM's weights of the action inputs.
  torch::manual_seed(9);
  A2CNet before(c);
  const torch::Tensor was = before->named_parameters()["lstm.weight_ih"].slice(1, 64, 67);
  const torch::Tensor now = own.net()->named_parameters()["lstm.weight_ih"].slice(1, 64, 67);
  EXPECT_FALSE(torch::allclose(was, now));
}

TEST_F(A2C, PolicyAndCheckpointFilesRecordThePreviousActionInput) {
  NetConfig c = tiny();
  c.prev_action = true;
  c.frame_norm = true;
  torch::manual_seed(10);
  A2CNet net(c);
  const std::string path = (dir_ / "policy.pt").string();
  save_policy(net, path);
  A2CNet loaded = load_policy(path);
  EXPECT_TRUE(loaded->config().prev_action);
  EXPECT_TRUE(loaded->config().frame_norm);
  {
    torch::NoGradGuard no_grad;
    const auto obs = torch::rand({1, 3, 16, 16});
    const auto s = net->took(net->initial_state(1), torch::tensor({2}, torch::kInt64));
    EXPECT_TRUE(torch::equal(net->step(obs, s).logits, loaded->step(obs, s).logits));
  }
  NetConfig unnormed = c;
  unnormed.frame_norm = false;
  A2CNet half(unnormed);
  save_policy(half, path, true);
  EXPECT_TRUE(load_policy(path)->config().prev_action);
  EXPECT_FALSE(load_policy(path)->config().frame_norm);
  // A checkpoint resumes only into a network that takes the same inputs.
  const std::string ckpt = (dir_ / "latest.pt").string();
  Learner plain(A2CNet(tiny()), A2CConfig{}), with(A2CNet(c), A2CConfig{});
  save_checkpoint(plain, TrainingState{}, ckpt);
  try {
    load_checkpoint(with, ckpt);
    FAIL() << "a checkpoint without the previous action resumed into a network with it";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(ckpt + ": ", 0), 0u) << what;
    EXPECT_NE(what.find("--prev-action"), std::string::npos) << what;
  }
  save_checkpoint(with, TrainingState{}, ckpt);
  EXPECT_THROW(load_checkpoint(plain, ckpt), std::runtime_error);
  EXPECT_NO_THROW(load_checkpoint(with, ckpt));
}

TEST_F(A2C, BadPolicyFilesGetOneLineNamingTheFile) {
  const std::string text = (dir_ / "notes.txt").string();
  std::ofstream(text) << "not a policy\n";
  for (const std::string& path : {text, (dir_ / "missing.pt").string()}) {
    try {
      load_policy(path);
      FAIL() << "no error for " << path;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
  // A policy of another network shape cannot resume this training.
  A2CNet other(NetConfig{16, 16, 4, 2, 12, 3});
  const std::string wrong = (dir_ / "other.pt").string();
  save_policy(other, wrong);
  Learner learner(A2CNet(tiny()), A2CConfig{});
  try {
    load_checkpoint(learner, wrong);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("differs"), std::string::npos) << e.what();
  }
  // A policy file is not a checkpoint.
  save_policy(learner.net(), wrong);
  EXPECT_THROW(load_checkpoint(learner, wrong), std::runtime_error);
}

}  // namespace
}  // namespace follow::a2c
