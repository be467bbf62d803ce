// The shipped policy stepped live: its LSTM state carries from step to step and a reset
// brings the episode start's back; a network that takes the previous action is fed the
// one chosen; bad files and frames are refused with one line.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "a2c_agent/a2c.hpp"
#include "follow_deploy/policy_runner.hpp"

namespace {

using follow::deploy::PolicyRunner;
using follow::episode::Frame;

std::vector<Frame> frames(int n, int w, int h) {
  std::mt19937 rng(3);
  std::vector<Frame> out(static_cast<std::size_t>(n));
  for (auto& f : out) {
    f.width = static_cast<std::uint32_t>(w);
    f.height = static_cast<std::uint32_t>(h);
    f.rgb.resize(static_cast<std::size_t>(w) * h * 3);
    for (auto& b : f.rgb) b = static_cast<std::uint8_t>(rng() & 0xFF);
  }
  return out;
}

TEST(PolicyRunner, TheStateCarriesAcrossStepsAndResetRestartsTheEpisode) {
  PolicyRunner p(FOLLOW_SHIPPED_POLICY);
  ASSERT_EQ(p.width(), 128);
  ASSERT_EQ(p.height(), 128);
  const auto fs = frames(6, 128, 128);
  std::vector<std::array<float, 3>> first;
  for (const auto& f : fs) {
    const int a = p.act(f);
    EXPECT_GE(a, 0);
    EXPECT_LT(a, 3);
    first.push_back(p.logits());
  }
  // The same frame again, with the state the six steps left: other logits.
  p.act(fs[0]);
  EXPECT_NE(p.logits(), first[0]);
  p.reset();
  for (std::size_t i = 0; i < fs.size(); ++i) {
    p.act(fs[i]);
    EXPECT_EQ(p.logits(), first[i]) << "step " << i;
  }
}

TEST(PolicyRunner, APolicyThatTakesThePreviousActionIsFedTheOneItChose) {
  namespace a2c = follow::a2c;
  a2c::NetConfig c{16, 16, 4, 2, 8, 3};
  c.prev_action = true;
  torch::manual_seed(11);
  a2c::A2CNet net(c);
  const std::string path = testing::TempDir() + "prev_action_policy.pt";
  a2c::save_policy(net, path);
  PolicyRunner p(path);
  torch::NoGradGuard no_grad;
  a2c::LstmState s = net->initial_state(1);
  for (const auto& f : frames(12, 16, 16)) {
    const int a = p.act(f);
    const auto pixels = torch::from_blob(const_cast<std::uint8_t*>(f.rgb.data()), {1, 16, 16, 3}, torch::kUInt8);
    const a2c::StepOutput out = net->step(a2c::frames_to_input(pixels, c), s);
    for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(p.logits()[static_cast<std::size_t>(i)], out.logits[0][i].item<float>());
    ASSERT_EQ(a, out.logits[0].argmax().item<std::int64_t>());
    s = net->took(out.state, torch::tensor({std::int64_t{a}}));  // even action 0 is an input other than none
  }
}

TEST(PolicyRunner, AFrameOfAnotherSizeIsRefused) {
  PolicyRunner p(FOLLOW_SHIPPED_POLICY);
  EXPECT_THROW(p.act(frames(1, 64, 64)[0]), std::invalid_argument);
}

TEST(PolicyRunner, AFileThatIsNotAPolicyIsNamed) {
  const std::string path = testing::TempDir() + "not_a_policy.pt";
  std::ofstream(path) << "hello";
  try {
    PolicyRunner p(path);
    FAIL() << "loaded " << path;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
