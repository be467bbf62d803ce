#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "actor_driver/scenario_map.hpp"

namespace follow::actor {
namespace {

TEST(ScenarioMap, DrawsWallsAndTrajectory) {
  const auto s = scenario::load_scenario(scenario::resolve_scenario("test_irregular_room"));
  const cv::Mat img = draw_scenario_map(s);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.type(), CV_8UC3);
  // Outer wall faces at x = +-6.1 m and y = +-4.6 m, 0.5 m margins, 50 px/m, a 40 px title.
  EXPECT_EQ(img.cols, 660);
  EXPECT_EQ(img.rows, 510 + 40);
  int wall = 0, path = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      wall += p == cv::Vec3b(70, 70, 70);
      path += p == cv::Vec3b(200, 120, 30);
    }
  EXPECT_GT(wall, 1000);
  EXPECT_GT(path, 500);
}

TEST(ScenarioMap, UnwritablePathIsAClearError) {
  const auto s = scenario::load_scenario(scenario::resolve_scenario("test_trapezoid"));
  try {
    write_scenario_map(s, "/nonexistent_dir/map.png");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir/map.png"), std::string::npos);
  }
}

}  // namespace
}  // namespace follow::actor
