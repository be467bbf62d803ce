#include <gtest/gtest.h>

#include <cmath>

#include "reward_monitor/judge.hpp"

namespace follow::reward {
namespace {

RewardTerms seen() {
  RewardTerms t;
  t.distance = 2.0;
  t.bearing = 0.0;
  return t;
}
RewardTerms at(double distance, double bearing_deg) {
  RewardTerms t;
  t.distance = distance;
  t.bearing = bearing_deg * M_PI / 180.0;
  return t;
}
RewardTerms behind() { return at(2.0, 180.0); }

TEST(Judge, OneHundredFiftyStepsInViewSucceed) {
  EpisodeJudge judge({});
  for (int i = 1; i < 150; ++i) {
    const Verdict v = judge.judge(seen(), Contact::kNone);
    ASSERT_EQ(v.status, Status::kRunning) << "step " << i;
    ASSERT_EQ(v.step, i);
  }
  const Verdict last = judge.judge(seen(), Contact::kNone);
  EXPECT_EQ(last.step, 150);
  EXPECT_EQ(last.status, Status::kSuccess);
  EXPECT_EQ(last.cause, Cause::kStepLimit);
}

TEST(Judge, TenLostStepsInARowFail) {
  EpisodeJudge judge({});
  for (int i = 1; i <= 9; ++i) EXPECT_EQ(judge.judge(behind(), Contact::kNone).status, Status::kRunning);
  const Verdict v = judge.judge(behind(), Contact::kNone);
  EXPECT_EQ(v.status, Status::kFailure);
  EXPECT_EQ(v.cause, Cause::kPersonLost);
  EXPECT_EQ(v.lost_steps, 10);
  EXPECT_EQ(v.step, 10);
}

TEST(Judge, LostCounterResetsWhenThePersonIsSeenAgain) {
  EpisodeJudge judge({});
  for (int i = 1; i <= 9; ++i) judge.judge(behind(), Contact::kNone);
  EXPECT_EQ(judge.last().lost_steps, 9);
  const Verdict again = judge.judge(seen(), Contact::kNone);
  EXPECT_EQ(again.lost_steps, 0);
  EXPECT_TRUE(again.person_in_view);
  for (int i = 1; i <= 9; ++i) EXPECT_EQ(judge.judge(behind(), Contact::kNone).status, Status::kRunning);
  EXPECT_EQ(judge.judge(behind(), Contact::kNone).cause, Cause::kPersonLost);
  EXPECT_EQ(judge.last().step, 20);
}

TEST(Judge, TooFarOrOutsideTheFieldOfViewCountsAsLost) {
  EpisodeJudge judge({});  // 5 m, 58 degree lens: +-29 degrees
  EXPECT_TRUE(judge.in_view(at(5.0, 0)));
  EXPECT_FALSE(judge.in_view(at(5.01, 0)));
  EXPECT_TRUE(judge.in_view(at(2.0, 28.9)));
  EXPECT_FALSE(judge.in_view(at(2.0, 29.1)));
  EXPECT_FALSE(judge.in_view(at(2.0, -29.1)));
  TerminationParams wide;
  wide.camera_hfov = 90.0 * M_PI / 180.0;  // a wider lens in the URDF
  EXPECT_TRUE(EpisodeJudge(wide).in_view(at(2.0, 44.0)));
}

TEST(Judge, EachCollisionKindFailsWithItsCause) {
  const std::pair<Contact, Cause> cases[] = {{Contact::kWall, Cause::kCollisionWall},
                                             {Contact::kObstacle, Cause::kCollisionObstacle},
                                             {Contact::kPerson, Cause::kCollisionPerson}};
  for (const auto& [contact, cause] : cases) {
    EpisodeJudge judge({});
    judge.judge(seen(), Contact::kNone);
    const Verdict v = judge.judge(seen(), contact);
    EXPECT_EQ(v.status, Status::kFailure);
    EXPECT_EQ(v.cause, cause);
    EXPECT_EQ(v.step, 2);
  }
  TerminationParams lenient;
  lenient.fail_on_collision = false;
  EpisodeJudge judge(lenient);
  EXPECT_EQ(judge.judge(seen(), Contact::kWall).status, Status::kRunning);
}

TEST(Judge, AFinishedEpisodeStaysFinished) {
  EpisodeJudge judge({});
  judge.judge(seen(), Contact::kWall);
  const Verdict again = judge.judge(seen(), Contact::kNone);
  EXPECT_EQ(again.step, 1);
  EXPECT_EQ(again.cause, Cause::kCollisionWall);
  EXPECT_EQ(judge.abort().cause, Cause::kCollisionWall);
  judge.reset();
  EXPECT_EQ(judge.judge(seen(), Contact::kNone).status, Status::kRunning);
  EXPECT_EQ(judge.abort().cause, Cause::kAborted);
}

TEST(Judge, BadParametersAreRefused) {
  TerminationParams p;
  p.lost_steps_limit = 0;
  EXPECT_THROW(EpisodeJudge{p}, std::invalid_argument);
  p = {};
  p.camera_hfov = -1;
  EXPECT_THROW(EpisodeJudge{p}, std::invalid_argument);
  p = {};
  p.lost_distance = std::nan("");
  EXPECT_THROW(EpisodeJudge{p}, std::invalid_argument);
}

TEST(Judge, CauseNamesRoundTrip) {
  for (Cause c : {Cause::kNone, Cause::kStepLimit, Cause::kPersonLost, Cause::kCollisionWall,
                  Cause::kCollisionObstacle, Cause::kCollisionPerson, Cause::kAborted})
    EXPECT_EQ(parse_cause(to_string(c)), c);
  EXPECT_THROW(parse_cause("tired"), std::invalid_argument);
}

}  // namespace
}  // namespace follow::reward
