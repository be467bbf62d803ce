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
      {"--value-norm", 0},  {"--advantage-norm", 0}, {"--frame-norm", 0},  {"--lr-decay", 2}};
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
  EXPECT_FALSE(default_recipe().method.empty());
  EXPECT_EQ(default_recipe().label, "imitation");
  ASSERT_FALSE(default_recipe().staged());
  // The shipped policy's path: 420,000 steps of imitation on standardised frames, Adam at 1e-3
  // held for the first half and decayed to 0 over the second, the update's forward pass in bfloat16.
  EXPECT_EQ(default_recipe().name, "imitation-fast-bf16");
  EXPECT_TRUE(has(w, "--bf16-update"));
  EXPECT_EQ(value(w, "--steps"), "420000");
  EXPECT_EQ(value(w, "--lr"), "1e-3");
  EXPECT_EQ(value(w, "--lr-decay"), "210000");
  EXPECT_EQ(value(w, "--pg-coef"), "0") << "imitation: no reward reaches the weights";
  EXPECT_EQ(value(w, "--value-coef"), "0");
  EXPECT_EQ(value(w, "--teacher-coef"), "1");
  EXPECT_TRUE(has(w, "--safe-teacher"));
  EXPECT_TRUE(has(w, "--frame-norm"));
  EXPECT_EQ(value(w, "--train-worlds"), "200");
  EXPECT_EQ(value(w, "--envs"), "8");
  EXPECT_EQ(value(w, "--seed"), "1");
  EXPECT_EQ(value(w, "--out"), "runs/train-imitation-fast-bf16-seed1") << "named after the recipe and its seed";
  EXPECT_EQ(value(expand_recipe({"--seed", "2"}, arity, used), "--out"), "runs/train-imitation-fast-bf16-seed2");
  EXPECT_FALSE(has(expand_recipe({"--recipe", "imitation-fast"}, arity, used), "--bf16-update"))
      << "IMF-420's recipe, shipped before, updates in 32 bits";
  EXPECT_EQ(value(expand_recipe({"--recipe", "paper"}, arity, used), "--out"), "runs/train-paper-seed1");
}

TEST(Recipes, TheFilesShippedBeforeStayOneFlagAway) {
  std::string used;
  EXPECT_TRUE(expand_recipe({"--recipe", "imitation-a2c"}, arity, used).empty())
      << "a staged recipe's stages are planned by plan_stages";
  EXPECT_EQ(used, "imitation-a2c");
  // L3N-FT's path: imitation, imitation on standardised frames, then A2C on them.
  const Recipe& r = find_recipe("imitation-a2c");
  EXPECT_EQ(r.label, "imitation then imitation+A2C");
  const auto plans = plan_stages(r, {}, arity);
  ASSERT_EQ(plans.size(), 3u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(value(plans[k].args, "--pg-coef"), "0") << "imitation first";
    EXPECT_TRUE(has(plans[k].args, "--safe-teacher"));
    EXPECT_EQ(plans[k].teacher_decay_to, 0.0) << "the teacher stays whole while it is the only target";
  }
  EXPECT_FALSE(has(plans[0].args, "--frame-norm")) << "the first 700,000 steps saw frames in [0, 1]";
  EXPECT_TRUE(has(plans[1].args, "--frame-norm"));
  EXPECT_EQ(value(plans[2].args, "--pg-coef"), "1") << "then A2C";
  EXPECT_TRUE(has(plans[2].args, "--value-norm"));
  EXPECT_TRUE(has(plans[2].args, "--frame-norm"));
  for (const auto& p : plans) EXPECT_EQ(value(p.args, "--train-worlds"), "200");
  EXPECT_EQ(plans[0].steps, 700000);
  EXPECT_EQ(plans[1].steps, 200000);
  EXPECT_EQ(plans[2].steps, 120000);
  EXPECT_EQ(plans[0].out, "runs/train-imitation-a2c-seed1/imitation");
  EXPECT_EQ(plans[2].out, "runs/train-imitation-a2c-seed1/a2c");
  EXPECT_EQ(value(plans[0].args, "--out"), plans[0].out);
  // L2-FT's: frames in [0, 1] throughout.
  const auto before = plan_stages(find_recipe("imitation-a2c-unnormalised"), {}, arity);
  ASSERT_EQ(before.size(), 2u);
  EXPECT_EQ(before[0].steps, 700000);
  EXPECT_EQ(before[1].steps, 120000);
  for (const auto& p : before) EXPECT_FALSE(has(p.args, "--frame-norm"));
}

TEST(Recipes, EveryRecipeSaysWhatItMakes) {
  for (const auto& r : recipes()) {
    EXPECT_FALSE(r.method.empty()) << r.name;
    EXPECT_FALSE(r.summary.empty()) << r.name;
    EXPECT_TRUE(r.label == "imitation" || r.label == "imitation then imitation+A2C" || r.label == "A2C")
        << r.name << ": " << r.label;
  }
  EXPECT_EQ(find_recipe("paper").label, "A2C");
}

TEST(Recipes, AStagedRecipeSharesTheUsersBudgetAndPassesTheirFlagsToEveryStage) {
  const Recipe& r = find_recipe("imitation-a2c-unnormalised");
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
  // Three stages share it the same way.
  const Recipe& three_stages = find_recipe("imitation-a2c");
  const auto three = plan_stages(three_stages, {"--steps", "1020"}, arity);
  ASSERT_EQ(three.size(), 3u);
  EXPECT_EQ(three[0].steps, 700);
  EXPECT_EQ(three[1].steps, 200);
  EXPECT_EQ(three[2].steps, 120);
  for (const auto& p : plan_stages(three_stages, {"--steps", "3"}, arity)) EXPECT_EQ(p.steps, 1) << p.name;
  EXPECT_THROW(plan_stages(three_stages, {"--steps", "2"}, arity), std::runtime_error);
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

TEST(Recipes, ADecayingRecipeDecaysOverTheRunsOwnSteps) {
  std::string used;
  const Recipe& r = find_recipe("imitation-fast");
  EXPECT_GT(r.lr_decay_from, 0.0);
  const Words w = expand_recipe({"--recipe", "imitation-fast"}, arity, used);
  EXPECT_EQ(value(w, "--steps"), "420000");
  EXPECT_EQ(value(w, "--lr"), "1e-3");
  const auto decay = std::find(w.begin(), w.end(), "--lr-decay");
  ASSERT_NE(decay, w.end());
  ASSERT_LT(decay + 2, w.end());
  EXPECT_EQ(*(decay + 1), "210000");
  EXPECT_EQ(*(decay + 2), "420000");
  const Words shorter = expand_recipe({"--recipe", "imitation-fast", "--steps", "100000"}, arity, used);
  const auto d = std::find(shorter.begin(), shorter.end(), "--lr-decay");
  ASSERT_LT(d + 2, shorter.end());
  EXPECT_EQ(*(d + 1), "50000") << "the user's budget decays over its own second half";
  EXPECT_EQ(*(d + 2), "100000");
  const Words own = expand_recipe({"--recipe", "imitation-fast", "--lr-decay", "5", "10"}, arity, used);
  EXPECT_EQ(value(own, "--lr-decay"), "5") << "the user's schedule wins, given once";
  EXPECT_THROW(expand_recipe({"--recipe", "imitation-fast", "--resume", "runs/a/agent/latest.pt"}, arity, used),
               std::runtime_error);
  EXPECT_FALSE(has(expand_recipe({"--recipe", "imitation-frame-norm"}, arity, used), "--lr-decay"))
      << "IM-FN3's recipe keeps a constant rate";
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
  EXPECT_EQ(duration_estimate(r, 300000, 200), "about 25 min");  // 1,429 s and 100 s of worlds
  EXPECT_EQ(duration_estimate(r, 2100, 0), "about 10 s");
  // A staged recipe: each stage's share at its own rate, the worlds made once.
  const Recipe& staged = find_recipe("imitation-a2c-unnormalised");  // 700,000 at 140 and 120,000 at 170 steps/s
  EXPECT_EQ(duration_estimate(staged, 820000, 200), "about 97 min");
  // 700,000 at 140, 200,000 at 125 and 120,000 at 170 steps/s: 5,000 + 1,600 + 706 s, and 100 s of worlds.
  EXPECT_EQ(duration_estimate(find_recipe("imitation-a2c"), 1020000, 200), "about 123 min");
  // IM-FN3's: 700,000 steps at 260 steps/s, 2,692 s, and 100 s of worlds.
  EXPECT_EQ(duration_estimate(find_recipe("imitation-frame-norm"), 700000, 200), "about 47 min");
  // IMF-420's: 420,000 steps at 260 steps/s, 1,615 s, and none for worlds the cache holds.
  EXPECT_EQ(duration_estimate(find_recipe("imitation-fast"), 420000, 0), "about 27 min");
  // The default: the same steps at 315 steps/s, 1,333 s.
  EXPECT_EQ(duration_estimate(default_recipe(), 420000, 0), "about 22 min");
}

TEST(Recipes, ABfloat16RecipeIsEstimatedAtItsThirtyTwoBitRateWhereTheCpuDeclinesIt) {
  // The default asks for bfloat16: 315 steps/s with it, imitation-fast's 260 without (the
  // learner then runs imitation-fast's 32-bit update).
  const Recipe& r = default_recipe();
  ASSERT_GT(r.steps_per_s_32bit, 0);
  EXPECT_EQ(recipe_rate(r, false), 315);
  EXPECT_EQ(recipe_rate(r, true), find_recipe("imitation-fast").steps_per_s);
  EXPECT_EQ(duration_estimate(r, 420000, 0, true), "about 27 min");
  // A recipe that asks for no bfloat16 keeps its rate either way.
  const Recipe& fast = find_recipe("imitation-fast");
  EXPECT_EQ(fast.steps_per_s_32bit, 0);
  EXPECT_EQ(recipe_rate(fast, true), fast.steps_per_s);
  // What train says before it starts: the rate it estimates at, and why.
  const std::string declined = recipe_start_message(r, "orchestrator train", 420000, 0, false, "no avx512_bf16");
  EXPECT_NE(declined.find("about 27 min on a 2-core machine like ours (260 steps/s measured, the update in 32 bits: "
                          "no avx512_bf16), while its episodes"),
            std::string::npos)
      << declined;
  const std::string kept = recipe_start_message(r, "orchestrator train", 420000, 0, true, "");
  EXPECT_NE(kept.find("\norchestrator: orchestrator train\norchestrator: about 22 min on a 2-core machine like ours "
                      "(315 steps/s measured)\n"),
            std::string::npos)
      << kept;
  EXPECT_EQ(kept.rfind("orchestrator: recipe " + r.name + ", " + r.method + ": " + r.summary + "\n", 0), 0u) << kept;
  // Every recipe with a 32-bit rate asks for bfloat16, and every one asking for it has one.
  for (const Recipe& each : recipes()) {
    bool asks = false;
    for (const auto& g : each.groups) asks = asks || (!g.empty() && g.front() == "--bf16-update");
    EXPECT_EQ(asks, each.steps_per_s_32bit > 0) << each.name;
  }
}

}  // namespace
}  // namespace follow::orchestrator
