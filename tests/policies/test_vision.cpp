// The vision follower on frames the simulator renders: the person where the geometry puts
// them, the detector's estimate of bearing and distance, and the controller on it.
#include "follow_policies/vision.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "person_frames.hpp"

namespace follow::policies {
namespace {

class Vision : public ::testing::Test {
 protected:
  Vision() : follower_(VisionOptions{frames_.robot().camera.horizontal_fov}) {}

  std::optional<Detection> look(double distance, double bearing, double phase = 0.3) {
    return follower_.detect(frames_.render(distance, bearing, true, phase).data(), 128, 128);
  }

  PersonFrames frames_;
  VisionFollower follower_;
};

TEST_F(Vision, BearingAndDistanceOfARenderedPersonAreEstimated) {
  int found = 0, tried = 0;
  for (double distance : {1.8, 2.2, 2.8})
    for (double bearing : {-0.3, -0.15, 0.0, 0.15, 0.3})
      for (double phase : {0.0, 0.4}) {
        ++tried;
        const auto d = look(distance, bearing, phase);
        if (!d) continue;
        ++found;
        EXPECT_NEAR(d->bearing, bearing, 0.12) << "at " << distance << " m, " << bearing << " rad";
        EXPECT_NEAR(d->distance, distance, 0.35 * distance) << "at " << distance << " m, " << bearing << " rad";
      }
  // HOG's people model was trained on photographs; our figure scores low and is missed in
  // about a third of these frames (19 of 30 when this was written). A drop below half is a
  // regression.
  std::printf("HOG found the person in %d of %d frames\n", found, tried);
  EXPECT_GE(found, tried / 2);
}

TEST_F(Vision, AnEmptyRoomHasNoPerson) {
  EXPECT_FALSE(follower_.detect(frames_.render(2.0, 0.0, false).data(), 128, 128).has_value());
}

TEST_F(Vision, TheControllerTurnsTowardThePersonAndSearchesWhereTheyWereLastSeen) {
  Detection left;
  left.bearing = 0.5;
  left.distance = 2.0;
  EXPECT_EQ(follower_.action(left), 1);  // turn left
  Detection ahead_far;
  ahead_far.distance = 3.0;
  EXPECT_EQ(follower_.action(ahead_far), 0);  // walk
  Detection right = left;
  right.bearing = -0.5;
  EXPECT_EQ(follower_.action(right), 2);
  EXPECT_EQ(follower_.action(std::nullopt), 2);  // lost: keep turning right, where they went
  follower_.reset();
  EXPECT_EQ(follower_.action(std::nullopt), 1);  // nothing known: search on the spot
}

}  // namespace
}  // namespace follow::policies
