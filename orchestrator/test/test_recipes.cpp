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
      {"--synchronous", 0}, {"--entropy", 1}};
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
  EXPECT_EQ(value(w, "--pg-coef"), "0");
  EXPECT_TRUE(has(w, "--safe-teacher"));
  EXPECT_FALSE(default_recipe().method.empty());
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
}

}  // namespace
}  // namespace follow::orchestrator
