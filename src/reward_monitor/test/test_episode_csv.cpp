#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "reward_monitor/episode_csv.hpp"

namespace follow::reward {
namespace {

namespace fs = std::filesystem;

class EpisodeCsvTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("episode_csv_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "episodes.csv").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  static EpisodeMetrics episode(std::uint32_t i) {
    EpisodeMetrics m;
    m.id = {i, 0, 1000 + i, "base_square"};
    m.accumulated_reward = 123.456789 + i;
    m.length = 150 - static_cast<int>(i);
    m.failed = i % 2 == 1;
    m.cause = m.failed ? Cause::kPersonLost : Cause::kStepLimit;
    m.mean_distance_error = 0.1 * i;
    m.in_view_fraction = 0.9;
    m.in_band_fraction = 0.5;
    m.closest_approach = 0.75;
    m.steps_too_close = 2;
    m.reacquisitions = 1;
    m.mean_reacquire_steps = 3.5;
    m.max_reacquire_steps = 4;
    return m;
  }

  fs::path dir_;
  std::string path_;
};

TEST_F(EpisodeCsvTest, EpisodesRoundTripExactly) {
  {
    EpisodeCsv csv(path_);
    for (std::uint32_t i = 0; i < 3; ++i) csv.append(episode(i));
  }
  const auto r = read_episode_csv(path_);
  ASSERT_TRUE(r.problems.empty());
  ASSERT_EQ(r.episodes.size(), 3u);
  for (std::uint32_t i = 0; i < 3; ++i) {
    EXPECT_EQ(to_csv_line(r.episodes[i]), to_csv_line(episode(i)));
    EXPECT_DOUBLE_EQ(r.episodes[i].accumulated_reward, episode(i).accumulated_reward);
  }
}

TEST_F(EpisodeCsvTest, HalfWrittenLineFromAKilledProcessIsRepairedBeforeAppending) {
  {
    EpisodeCsv csv(path_);
    csv.append(episode(0));
    csv.append(episode(1));
  }
  {  // what a writer killed in the middle of a line leaves behind
    std::ofstream out(path_, std::ios::app);
    out << to_csv_line(episode(2)).substr(0, 20);
  }
  const auto before = read_episode_csv(path_);
  EXPECT_EQ(before.episodes.size(), 2u);
  ASSERT_EQ(before.problems.size(), 1u);
  EXPECT_NE(before.problems[0].find("episodes.csv:4: unfinished line"), std::string::npos) << before.problems[0];

  EpisodeCsv csv(path_);  // the next run
  EXPECT_EQ(csv.repaired_bytes(), 20u);
  csv.append(episode(2));
  const auto after = read_episode_csv(path_);
  EXPECT_TRUE(after.problems.empty()) << after.problems.front();
  ASSERT_EQ(after.episodes.size(), 3u);
  EXPECT_EQ(to_csv_line(after.episodes[2]), to_csv_line(episode(2)));
}

TEST_F(EpisodeCsvTest, WritersSharingAFileSurviveOneKilledMidLine) {
  EpisodeCsv a(path_);  // two environments' monitors, one run's file
  EpisodeCsv b(path_);
  a.append(episode(0));
  b.append(episode(1));
  {  // a third writer of the same file is killed in the middle of a line
    std::ofstream out(path_, std::ios::app);
    out << to_csv_line(episode(9)).substr(0, 17);
  }
  a.append(episode(2));  // drops the unfinished line before appending
  b.append(episode(3));
  EXPECT_EQ(a.repaired_bytes(), 17u);
  const auto r = read_episode_csv(path_);
  EXPECT_TRUE(r.problems.empty()) << r.problems.front();
  ASSERT_EQ(r.episodes.size(), 4u);
  for (std::uint32_t i = 0; i < 4; ++i) EXPECT_EQ(to_csv_line(r.episodes[i]), to_csv_line(episode(i)));
}

TEST_F(EpisodeCsvTest, ForeignFileIsRefusedNamingIt) {
  std::ofstream(path_) << "time,value\n1,2\n";
  try {
    EpisodeCsv csv(path_);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("header"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_episode_csv(path_), std::runtime_error);
  EXPECT_THROW(EpisodeCsv((dir_ / "missing" / "x.csv").string()), std::runtime_error);
}

// A reader polling a live run can catch the file between its creation and its header.
TEST_F(EpisodeCsvTest, AFileCaughtBeforeItsHeaderIsCompleteHasNoEpisodesYet) {
  std::ofstream(path_).flush();
  auto r = read_episode_csv(path_);
  EXPECT_TRUE(r.episodes.empty());
  EXPECT_TRUE(r.problems.empty());
  std::ofstream(path_) << episode_csv_header().substr(0, 10);
  r = read_episode_csv(path_);
  EXPECT_TRUE(r.episodes.empty());
  EXPECT_TRUE(r.problems.empty());
  std::ofstream(path_) << "episode,sc";  // not the start of our header
  EXPECT_THROW(read_episode_csv(path_), std::runtime_error);
}

TEST_F(EpisodeCsvTest, CorruptLinesAreReportedWithTheirLineNumber) {
  {
    EpisodeCsv csv(path_);
    csv.append(episode(0));
  }
  std::ofstream(path_, std::ios::app) << "1,0,5,x,1.0,10,maybe,none,0,0,0,0,0,0,0,0\n1,2,3\n";
  const auto r = read_episode_csv(path_);
  EXPECT_EQ(r.episodes.size(), 1u);
  ASSERT_EQ(r.problems.size(), 2u);
  EXPECT_NE(r.problems[0].find(":3: failed is 'maybe'"), std::string::npos) << r.problems[0];
  EXPECT_NE(r.problems[1].find(":4: 3 fields"), std::string::npos) << r.problems[1];
}

TEST_F(EpisodeCsvTest, ScenarioNamesThatWouldBreakTheLineAreRefused) {
  EpisodeMetrics m = episode(0);
  m.id.scenario = "a,b";
  EXPECT_THROW(to_csv_line(m), std::invalid_argument);
}

}  // namespace
}  // namespace follow::reward
