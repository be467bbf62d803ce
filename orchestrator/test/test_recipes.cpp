// Training recipes: a recipe's flags in front of the user's, the user's winning.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <stdexcept>

#include "orchestrator/recipes.hpp"

namespace follow::orchestrator {
namespace {

using Words = std::vector<std::string>;

// The arities of the flags these tests use, as `orchestrator train` declares them.
int arity(const std::string& flag) {
  static const std::map<std::string, int> known = {
      {"--steps", 1},       {"--episodes", 1},     {"--envs", 1},          {"--lr", 1},
      {"--aux-coef", 1},    {"--teacher-coef", 1}, {"--pg-coef", 1},       {"--value-coef", 1},
      {"--max-grad-norm", 1}, {"--safe-teacher", 0}, {"--allow-lookalikes", 0}, {"--train-worlds", 1},
      {"--resume", 1},      {"--out", 1},          {"--teacher-decay", 2}, {"--overlap-update", 0},
      {"--synchronous", 0}, {"--entropy", 1},     {"--seed", 1},          {"--critic-warmup", 1},
      {"--value-norm", 0},  {"--advantage-norm", 0}};
  const auto it = known.find(flag);
  return it == known.end() ? -1 : it->second;
}

// The value that follows `flag` in `w`, or "" if it is not there; fails if it is there twice.
std::string value(const Words& w, const std::string& flag) {
  const auto n = std::count(w.begin(), w.end(), flag);
  EXPECT_LE(n, 1) << flag << " twice";
  const auto it = std::find(w.begin(), w.end(), flag);
  return it == w.end() || it + 1 == w.end() ? "" : *(it + 1);
}

bool has(const Words& w, const std::string& word) { return std::find(w.begin(), w.end(), word) != w.end(); }

TEST(Recipes, WithNothingNamedTheDefaultRecipeTrainsAndSaysSo) {
  std::string used;
  const Words w = expand_recipe({}, arity, used);
  EXPECT_EQ(used, default_recipe().name);
  EXPECT_TRUE(w.empty()) << "a staged recipe's stages are planned by plan_stages";
  EXPECT_FALSE(default_recipe().method.empty());
  ASSERT_TRUE(default_recipe().staged());
  const auto plans = plan_stages(default_recipe(), w, arity);
  ASSERT_EQ(plans.size(), 2u);
  EXPECT_EQ(value(plans[0].args, "--pg-coef"), "0") << "imitation first";
  EXPECT_TRUE(has(plans[0].args, "--safe-teacher"));
  EXPECT_EQ(value(plans[1].args, "--pg-coef"), "1") << "then A2C";
  EXPECT_TRUE(has(plans[1].args, "--value-norm"));
  EXPECT_EQ(value(plans[0].args, "--train-worlds"), value(plans[1].args, "--train-worlds"));
  EXPECT_EQ(plans[0].steps, 700000);
  EXPECT_EQ(plans[1].steps, 120000);
  EXPECT_EQ(plans[0].out, "runs/train-" + default_recipe().name + "-seed1/imitation");
  EXPECT_EQ(value(plans[0].args, "--out"), plans[0].out);
}

TEST(Recipes, AStagedRecipeSharesTheUsersBudgetAndPassesTheirFlagsToEveryStage) {
  const Recipe& r = find_recipe("imitation-a2c");
  const auto plans = plan_stages(r, {"--steps", "820", "--seed", "3", "--lr", "1e-3", "--envs", "2", "--out", "runs/z"}, arity);
  ASSERT_EQ(plans.size(), 2u);
  EXPECT_EQ(plans[0].steps, 700);
  EXPECT_EQ(plans[1].steps, 120);
  for (const auto& p : plans) {
    EXPECT_EQ(value(p.args, "--steps"), std::to_string(p.steps));
    EXPECT_EQ(value(p.args, "--seed"), "3");
    EXPECT_EQ(value(p.args, "--lr"), "1e-3");
    EXPECT_EQ(value(p.args, "--envs"), "2");
    EXPECT_EQ(value(p.args, "--out"), "runs/z/" + p.name);
    EXPECT_FALSE(has(p.args, "--resume"));
  }
  // The first stage starts fresh; the next resumes and decays the teacher over its own steps.
  EXPECT_EQ(stage_command(plans[0], "", 0), plans[0].args);
  const Words second = stage_command(plans[1], "runs/z/imitation/agent/latest.pt", 520);
  EXPECT_EQ(value(second, "--resume"), "runs/z/imitation/agent/latest.pt");
  const auto decay = std::find(second.begin(), second.end(), "--teacher-decay");
  ASSERT_NE(decay, second.end());
  ASSERT_GE(second.end() - decay, 3);
  EXPECT_EQ(*(decay + 1), "544");  // 520 + 0.2 x 120
  EXPECT_EQ(*(decay + 2), "640");  // 520 + 120
  // Every stage gets at least a step.
  const auto tiny = plan_stages(r, {"--steps", "2"}, arity);
  EXPECT_EQ(tiny[0].steps, 1);
  EXPECT_EQ(tiny[1].steps, 1);
}

TEST(Recipes, AStagedRecipeRefusesWhatItSetsItselfAndABadBudget) {
  const Recipe& r = find_recipe("imitation-a2c");
  for (const Words& bad : {Words{"--resume", "runs/a/agent/latest.pt"}, Words{"--teacher-decay", "1", "2"},
                           Words{"--steps", "1"}, Words{"--steps", "ten"}, Words{"--out"}}) {
    try {
      plan_stages(r, bad, arity);
      ADD_FAILURE() << bad.front() << " was taken";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(bad.front()), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(plan_stages(find_recipe("paper"), {}, arity), std::runtime_error);
}

TEST(Recipes, TheUsersFlagsOverrideTheRecipesAndItsOtherFlagsStay) {
  std::string used;
  const Words w = expand_recipe({"--recipe", "imitation", "--steps", "1000", "--lr=1e-4", "--out", "runs/x"}, arity, used);
  EXPECT_EQ(used, "imitation");
  EXPECT_EQ(value(w, "--steps"), "1000");
  EXPECT_FALSE(has(w, "--lr")) << "the recipe's --lr stayed beside the user's --lr=1e-4";
  EXPECT_TRUE(has(w, "--lr=1e-4"));
  EXPECT_EQ(value(w, "--train-worlds"), "200");
  EXPECT_EQ(value(w, "--envs"), "8");
  EXPECT_EQ(value(w, "--out"), "runs/x");
  EXPECT_FALSE(has(w, "--recipe"));
}

TEST(Recipes, ScenariosNamedJoinTheRecipesAndValuesAreNotTakenForScenarios) {
  std::string used;
  const Words w = expand_recipe({"--recipe=paper", "--teacher-decay", "100", "200", "--entropy", "-0.5"}, arity, used);
  EXPECT_EQ(used, "paper");
  EXPECT_TRUE(has(w, "train_base_square"));
  const Words named = expand_recipe({"--recipe", "imitation", "train_base_square"}, arity, used);
  EXPECT_TRUE(has(named, "train_base_square"));
  EXPECT_EQ(value(named, "--train-worlds"), "200");
}

TEST(Recipes, WithoutARecipeAScenarioTrainWorldsOrResumeIsTrainedAsGiven) {
  std::string used;
  for (const Words& args : {Words{"train_base_square", "--steps", "10"}, Words{"--train-worlds", "3"},
                            Words{"--resume", "runs/a/agent/latest.pt"}}) {
    EXPECT_EQ(expand_recipe(args, arity, used), args);
    EXPECT_EQ(used, "");
  }
  // A flag's value is not a scenario: the default recipe still applies.
  const Words w = expand_recipe({"--steps", "1000", "--out", "runs/y"}, arity, used);
  EXPECT_EQ(used, default_recipe().name);
  EXPECT_EQ(value(w, "--steps"), "1000");
  EXPECT_EQ(value(w, "--out"), "runs/y");
}

TEST(Recipes, ABadRecipeIsNamedWithTheKnownOnes) {
  std::string used;
  try {
    expand_recipe({"--recipe", "magic"}, arity, used);
    ADD_FAILURE() << "an unknown recipe was taken";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("magic"), std::string::npos) << what;
    EXPECT_NE(what.find("paper"), std::string::npos) << what;
  }
  EXPECT_THROW(expand_recipe({"--recipe"}, arity, used), std::runtime_error);
}

TEST(Recipes, EstimatesCountStepsAndWorlds) {
  const Recipe& r = find_recipe("paper");  // 210 steps/s
  EXPECT_EQ(duration_estimate(r, 300000, 0), "about 24 min");
  EXPECT_EQ(duration_estimate(r, 300000, 200), "about 28 min");
  EXPECT_EQ(duration_estimate(r, 2100, 0), "about 10 s");
  // A staged recipe: each stage's share at its own rate, the worlds made once.
  const Recipe& staged = find_recipe("imitation-a2c");  // 700,000 at 140 and 120,000 at 170 steps/s
  EXPECT_EQ(duration_estimate(staged, 820000, 200), "about 99 min");
}

}  // namespace
}  // namespace follow::orchestrator
