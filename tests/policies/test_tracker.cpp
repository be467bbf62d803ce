// The colour tracker on frames the simulator renders: it learns the person from the first
// frame, keeps them as they move across the view and away, drops them when they are gone,
// and searches toward where they went.
#include "follow_policies/tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "follow_episode/actions.hpp"
#include "person_frames.hpp"

namespace follow::policies {
namespace {

class Tracker : public ::testing::Test {
 protected:
  TrackerOptions options() const {
    TrackerOptions o;
    o.horizontal_fov = frames_.robot().camera.horizontal_fov;
    o.camera_height = frames_.robot().camera.X_BC.translation().z();
    o.hog_redetect = false;  // the colour model alone
    return o;
  }
  const std::vector<std::uint8_t>& frame(double distance, double bearing, bool visible = true) {
    return frames_.render(distance, bearing, visible);
  }

  PersonFrames frames_;
};

TEST_F(Tracker, TheFirstFrameTeachesThePersonWhereTheProtocolPutsThem) {
  ColourTracker tracker(options());
  const auto t = tracker.observe(frame(2.0, 0.0).data(), 128, 128);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(t->bearing, 0.0, 0.05);
  EXPECT_NEAR(t->distance, 2.0, 0.1);
  // The posterior marks the person's pixels, not the room's: the middle column of the
  // person's torso high, the frame's corners low.
  const auto& p = tracker.posterior();
  EXPECT_GT(p[80 * 128 + 64], 200);
  EXPECT_LT(p[5 * 128 + 5], 128);
  EXPECT_LT(p[5 * 128 + 122], 128);
}

TEST_F(Tracker, ItKeepsThePersonAcrossTheViewAndAway) {
  ColourTracker tracker(options());
  ASSERT_TRUE(tracker.observe(frame(2.0, 0.0).data(), 128, 128));
  tracker.action(tracker.observe(frame(2.0, 0.0).data(), 128, 128));
  // Walking away and to the left, then back to the right, a little each step; the robot
  // turns by its actions, so each frame is rendered in the robot's frame after that turn.
  double heading = 0.0;  // the robot's, in the world
  int frames = 0, close_in_bearing = 0;
  for (int k = 1; k <= 16; ++k) {
    const double world_bearing = 0.3 * std::sin(k * 0.35);
    const double distance = 2.0 + 0.1 * k;
    const double bearing = world_bearing - heading;
    const auto t = tracker.observe(frame(distance, bearing).data(), 128, 128);
    ASSERT_TRUE(t.has_value()) << "lost at step " << k;
    ++frames;
    if (std::abs(t->bearing - bearing) < 0.08) ++close_in_bearing;
    EXPECT_NEAR(t->distance, distance, 0.3 * distance) << "at step " << k;
    const int a = tracker.action(t);
    heading += episode::kPaperActions[a].angular * 0.5;
  }
  EXPECT_GE(close_in_bearing, frames - 2);
}

TEST_F(Tracker, ItLosesAPersonWhoIsGoneAndSearchesWhereTheyWent) {
  ColourTracker tracker(options());
  ASSERT_TRUE(tracker.observe(frame(2.0, 0.0).data(), 128, 128));
  // The person walks out to the right; the robot turns right after them.
  auto t = tracker.observe(frame(2.2, -0.35).data(), 128, 128);
  ASSERT_TRUE(t.has_value());
  EXPECT_LT(t->bearing, -0.2);
  EXPECT_EQ(tracker.action(t), 2);
  // Gone from the view (an empty room): lost, and it keeps turning right.
  EXPECT_FALSE(tracker.observe(frame(2.4, 0.0, false).data(), 128, 128).has_value());
  EXPECT_EQ(tracker.action(std::nullopt), 2);
  EXPECT_EQ(tracker.action(std::nullopt), 2);
  // Back in view: found again, far to the right of where the search started.
  t = tracker.observe(frame(2.4, -0.2).data(), 128, 128);
  ASSERT_TRUE(t.has_value());
  EXPECT_TRUE(t->reacquired);
  EXPECT_NEAR(t->bearing, -0.2, 0.1);
}

TEST_F(Tracker, ResetStartsANewEpisodeFromItsFirstFrame) {
  ColourTracker tracker(options());
  ASSERT_TRUE(tracker.observe(frame(2.0, 0.0).data(), 128, 128));
  EXPECT_TRUE(tracker.initialised());
  tracker.reset();
  EXPECT_FALSE(tracker.initialised());
  EXPECT_EQ(tracker.action(std::nullopt), 1);  // nothing seen yet: search to the left
  tracker.reset();
  const auto t = tracker.observe(frame(2.0, 0.0).data(), 128, 128);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(t->bearing, 0.0, 0.05);
}

TEST_F(Tracker, ATinyFrameIsNoPerson) {
  ColourTracker tracker(options());
  std::vector<std::uint8_t> tiny(8 * 8 * 3, 128);
  EXPECT_FALSE(tracker.observe(tiny.data(), 8, 8).has_value());
}

}  // namespace
}  // namespace follow::policies
