// The shipped policy stepped live: its LSTM state carries from step to step and a reset
// brings the episode start's back; bad files and frames are refused with one line.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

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
