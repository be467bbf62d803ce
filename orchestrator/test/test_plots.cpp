#include "orchestrator/plots.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

namespace follow::orchestrator {
namespace {

namespace fs = std::filesystem;

TEST(Plots, MovingAverageUsesWhatThereIsAtTheStart) {
  EXPECT_EQ(moving_average({2, 4, 6, 8}, 2), (std::vector<double>{2, 3, 5, 7}));
  EXPECT_EQ(moving_average({1, 2, 3}, 10), (std::vector<double>{1, 1.5, 2}));
}

TEST(Plots, APlotIsAPngOfItsPanelsWithTheLineDrawn) {
  const fs::path file = fs::temp_directory_path() / ("plot_" + std::to_string(getpid()) + ".png");
  Panel p{"accumulated reward", "episode", "reward", {{"oracle", {0, 1, 2, 3}, {10, 1200, 1150, 1210}}}};
  Panel empty{"nothing yet", "episode", "length", {}};
  write_plot(file.string(), {p, empty}, 600, 250);
  const cv::Mat img = cv::imread(file.string());
  fs::remove(file);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 600);
  EXPECT_EQ(img.rows, 500);
  // The series' colour (BGR 180, 119, 31) is on the canvas somewhere in the first panel.
  int coloured = 0;
  for (int y = 0; y < 250; ++y)
    for (int x = 0; x < 600; ++x) {
      const auto& px = img.at<cv::Vec3b>(y, x);
      coloured += std::abs(px[0] - 180) < 30 && std::abs(px[1] - 119) < 30 && std::abs(px[2] - 31) < 30;
    }
  EXPECT_GT(coloured, 100);
}

TEST(Plots, AnUnwritablePathIsOneLineNamingIt) {
  try {
    write_plot("/nonexistent-dir/plot.png", {Panel{"t", "x", "y", {}}});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/plot.png"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace follow::orchestrator
