#include "orchestrator/recipes.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <set>
#include <stdexcept>

namespace follow::orchestrator {
namespace {

// The learner's flags of the imitation runs: the teacher's action is the only target (no
// reward reaches the weights), on the learner's own rollouts (DAgger with the learner
// driving), with the auxiliary head.
const std::vector<std::vector<std::string>> kImitation = {
    {"--envs", "8"},        {"--steps", "300000"},  {"--episodes", "1000000"}, {"--aux-coef", "0.5"},
    {"--teacher-coef", "1"}, {"--safe-teacher"},     {"--pg-coef", "0"},        {"--value-coef", "0"},
    {"--lr", "3e-4"},       {"--max-grad-norm", "5"}, {"--seed", "1"}};

// The learner's flags of the fine-tune after imitation: the paper's A2C from Eq. 1 with the
// critic's targets normalised by running statistics (PopArt) and the advantages normalised,
// the safe teacher's term kept while the critic, which imitation never trained, catches up
// alone for its first 150 updates (24,000 steps), then decayed (the driver's --teacher-decay).
const std::vector<std::vector<std::string>> kFineTune = {
    {"--envs", "8"},          {"--episodes", "1000000"}, {"--safe-teacher"},       {"--teacher-coef", "1"},
    {"--pg-coef", "1"},       {"--value-coef", "0.5"},   {"--aux-coef", "0.5"},    {"--critic-warmup", "150"},
    {"--lr", "1e-4"},         {"--max-grad-norm", "5"},  {"--value-norm"},         {"--advantage-norm"},
    {"--seed", "1"}};

// `groups` with the value of `flag` set to `value`.
std::vector<std::vector<std::string>> setting(std::vector<std::vector<std::string>> groups, const std::string& flag,
                                              const std::string& value) {
  for (auto& g : groups)
    if (g.front() == flag) g = {flag, value};
  return groups;
}

std::vector<std::vector<std::string>> with(std::vector<std::vector<std::string>> front,
                                           const std::vector<std::vector<std::string>>& rest) {
  front.insert(front.end(), rest.begin(), rest.end());
  return front;
}

// Flags that set one thing two ways: giving either overrides a recipe's other.
std::string canonical(const std::string& flag) {
  if (flag == "--overlap-update") return "--synchronous";
  return flag;
}

// The user's words, a flag with its values one group, a scenario a group of its own.
struct UserWords {
  std::vector<std::vector<std::string>> groups;
  std::set<std::string> given;  // flags, canonical
  bool named_scenario = false;
  std::vector<std::string> flat() const {
    std::vector<std::string> w;
    for (const auto& g : groups) w.insert(w.end(), g.begin(), g.end());
    return w;
  }
};

UserWords group_words(const std::vector<std::string>& args, const FlagArity& arity) {
  UserWords u;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    std::vector<std::string> g{a};
    if (a.size() > 1 && a[0] == '-') {
      const std::string name = a.substr(0, a.find('='));
      u.given.insert(canonical(name));
      const int n = a.find('=') == std::string::npos ? arity(name) : 0;
      for (int k = 0; k < n && i + 1 < args.size() && (args[i + 1].empty() || args[i + 1][0] != '-' ||
                                                       std::isdigit(static_cast<unsigned char>(args[i + 1][1])));
           ++k)
        g.push_back(args[++i]);
    } else {
      u.named_scenario = true;
    }
    u.groups.push_back(std::move(g));
  }
  return u;
}

// The recipe's groups the user does not override, then the user's words.
std::vector<std::string> expand_groups(const std::vector<std::vector<std::string>>& groups, const UserWords& user) {
  std::vector<std::string> out;
  for (const auto& g : groups) {
    if (g.front()[0] == '-' && user.given.count(canonical(g.front()))) continue;  // the user's own value wins
    out.insert(out.end(), g.begin(), g.end());
  }
  const auto w = user.flat();
  out.insert(out.end(), w.begin(), w.end());
  return out;
}

// The value of a flag given as "--flag V" or "--flag=V" in one group; "" when absent.
std::string group_value(const std::vector<std::string>& g) {
  const auto eq = g.front().find('=');
  if (eq != std::string::npos) return g.front().substr(eq + 1);
  return g.size() > 1 ? g[1] : "";
}

std::string flag_name(const std::vector<std::string>& g) { return g.front().substr(0, g.front().find('=')); }

// The value of `flag` in the first of `groups` to give it; "" when none does.
std::string value_in(const std::vector<std::vector<std::string>>& groups, const std::string& flag) {
  for (const auto& g : groups)
    if (flag_name(g) == flag) return group_value(g);
  return "";
}

// A recipe's run directory when the user names none: runs/train-NAME-seedS.
std::string default_out(const Recipe& r, const std::string& seed) {
  return "runs/train-" + r.name + "-seed" + (seed.empty() ? "1" : seed);
}

// A staged recipe's budget: its stages' steps together.
long stages_steps(const Recipe& r) {
  long total = 0;
  for (const auto& st : r.stages) total += st.steps;
  return total;
}

// imitation-frame-norm's rate, measured with the recipe as one command, seed 1, alone on the
// machine: 700,060 steps in 2,691 s. imitation-fast and imitation-fast-bf16's 32-bit fallback
// make the same computation a step.
constexpr double kFrameNormImitationRate = 260;

// imitation-fast's flags (IMF-420's), which imitation-fast-bf16 extends: the imitation on
// standardised frames at Adam 1e-3 for 420,000 steps.
std::vector<std::vector<std::string>> imitation_fast() {
  return setting(setting(with({{"--train-worlds", "200"}, {"--frame-norm"}}, kImitation), "--steps", "420000"), "--lr",
                 "1e-3");
}

}  // namespace

// Each recipe's steps/s is a measured rate. The default's was measured with the update
// thread keeping its memory (one malloc arena, a2c::keep_freed_memory); every other one
// before that fix, when the update ran about 3x slower: their estimates are high, by how
// much not measured.
const std::vector<Recipe>& recipes() {
  static const std::vector<Recipe> all = {
      {"imitation-frame-norm", "imitation of the safe teacher (DAgger, the learner driving), frames standardised",
       "IM-FN3's recipe (shipped before IMF-420, docs/results.md; it was made by resumed runs with these flags): "
       "700,000 steps of imitation with each frame standardised (--frame-norm) from the first step, on 200 worlds of "
       "rooms-v1's train split, a world drawn each episode, 8 environments",
       "imitation",
       setting(with({{"--train-worlds", "200"}, {"--frame-norm"}}, kImitation), "--steps", "700000"),
       kFrameNormImitationRate,
       700000,
       {}},
      {"imitation-fast",
       "imitation of the safe teacher (DAgger, the learner driving), frames standardised, a higher learning rate "
       "decayed",
       "IMF-420's recipe (the policy shipped before IMF-B16, docs/results.md): imitation-frame-norm's imitation at Adam "
       "1e-3 (its 3e-4), held for the first half of 420,000 steps and lowered linearly to 0 over the second "
       "(--lr-decay, from the run's --steps), on 200 worlds of rooms-v1's train split, a world drawn each episode, "
       "8 environments",
       "imitation",
       imitation_fast(),
       kFrameNormImitationRate,  // imitation-frame-norm's computation, a step for a step (IMF-420's seed 2, alone: 274 steps/s)
       420000,
       {},
       0.5},
      {"imitation-fast-bf16",
       "imitation of the safe teacher (DAgger, the learner driving), frames standardised, a higher learning rate "
       "decayed, the update's forward pass in bfloat16",
       "the shipped policy's recipe (IMF-B16, seed 2, docs/results.md): imitation-fast's imitation (Adam at 1e-3, "
       "held for the first half of 420,000 steps and lowered linearly to 0 over the second) with the update's "
       "forward pass in bfloat16 (--bf16-update; acting, the gradients and the weights stay 32-bit), on 200 worlds "
       "of rooms-v1's train split, a world drawn each episode, 8 environments",
       "imitation",
       with({{"--bf16-update"}}, imitation_fast()),
       315,  // IMF-B16's seeds 1 and 2, each alone on the machine: 319 and 314 steps/s
       420000,
       {},
       0.5,
       kFrameNormImitationRate},  // where the CPU has no bfloat16: imitation-fast's computation
      {"imitation-a2c",
       "imitation of the safe teacher (DAgger), then A2C from Eq. 1 with a normalised critic, frames standardised "
       "from step 700,000",
       "L3N-FT's recipe (the policy shipped before IM-FN3, docs/experiments.md; it was made by resumed runs with these "
       "flags): 700,000 steps of imitation on frames scaled to [0, 1], 200,000 more with each frame standardised "
       "(--frame-norm), then 120,000 of A2C on standardised frames, each stage resumed from the last checkpoint of "
       "the one before, all on 200 worlds of rooms-v1's train split, a world drawn each episode, 8 environments",
       "imitation then imitation+A2C",
       {},
       0,
       0,
       {{"imitation", with({{"--train-worlds", "200"}}, kImitation), 700000, 0, 0, 140},
        {"imitation-frame-norm", with({{"--train-worlds", "200"}, {"--frame-norm"}}, kImitation), 200000, 0, 0, 125},
        {"a2c", with({{"--train-worlds", "200"}, {"--frame-norm"}}, kFineTune), 120000, 0.2, 1.0, 170}}},
      {"imitation-a2c-unnormalised", "imitation of the safe teacher (DAgger), then A2C from Eq. 1 with a normalised critic",
       "L2-FT's recipe (the policy shipped before L3N-FT, docs/experiments.md): 700,000 steps of imitation, then 120,000 "
       "of A2C resumed from its last checkpoint, frames scaled to [0, 1] throughout, on 200 worlds of rooms-v1's "
       "train split, a world drawn each episode, 8 environments",
       "imitation then imitation+A2C",
       {},
       0,
       0,
       {{"imitation", with({{"--train-worlds", "200"}}, kImitation), 700000, 0, 0, 140},
        {"a2c", with({{"--train-worlds", "200"}}, kFineTune), 120000, 0.2, 1.0, 170}}},
      {"imitation", "imitation of the safe teacher (DAgger, the learner driving)",
       "imitation as P-IM (shipped before IM-A2C) was trained: 300,000 steps on frames scaled to [0, 1] "
       "(imitation-frame-norm runs 700,000 on standardised frames) on 200 worlds of rooms-v1's train split, "
       "a world drawn each episode, 8 environments",
       "imitation",
       with({{"--train-worlds", "200"}}, kImitation), 100, 300000, {}},
      {"imitation-lookalikes", "imitation of the safe teacher (DAgger, the learner driving)",
       "the recipe of the policy shipped before (IM-mix3): 300,000 steps on three look-alikes of tests 3 and 5 "
       "and an L-shaped room, 8 environments",
       "imitation",
       with({{"train_obstacle_colours"}, {"train_randomized_turns"}, {"train_l_room_both_ways"}, {"--allow-lookalikes"}},
            kImitation),
       230, 300000, {}},
      {"paper", "A2C from Eq. 1 (the paper's method, no teacher)",
       "the paper's setup: train_base_square, its 1000 episodes, 8 environments", "A2C", {{"train_base_square"}}, 210,
       25000, {}},
  };
  return all;
}

const Recipe& default_recipe() { return find_recipe("imitation-fast-bf16"); }

const Recipe& find_recipe(const std::string& name) {
  for (const auto& r : recipes())
    if (r.name == name) return r;
  throw std::runtime_error("--recipe " + name + ": no such recipe (" + recipe_names() + ")");
}

std::string recipe_names() {
  std::string n;
  for (const auto& r : recipes()) n += (n.empty() ? "" : ", ") + r.name;
  return n;
}

std::vector<std::string> expand_recipe(const std::vector<std::string>& args, const FlagArity& arity,
                                       std::string& recipe) {
  std::vector<std::string> rest;
  bool chosen = false;
  recipe.clear();
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--recipe" || a.rfind("--recipe=", 0) == 0) {
      if (a == "--recipe" && i + 1 >= args.size()) throw std::runtime_error("--recipe: name a recipe");
      recipe = a == "--recipe" ? args[++i] : a.substr(9);
      chosen = true;
      continue;
    }
    rest.push_back(a);
  }
  const UserWords user = group_words(rest, arity);
  if (!chosen) {
    if (user.named_scenario || user.given.count("--train-worlds") || user.given.count("--resume")) return rest;
    recipe = default_recipe().name;
  }
  const Recipe& r = find_recipe(recipe);
  if (r.staged()) return rest;  // its stages are planned by plan_stages
  std::vector<std::string> out = expand_groups(r.groups, user);
  if (r.lr_decay_from > 0 && !user.given.count("--lr-decay")) {
    if (user.given.count("--resume"))
      throw std::runtime_error("--resume: recipe " + r.name + " decays its learning rate over a run's steps from 0; "
                               "give --lr-decay START END yourself, in steps counted from the first run's start");
    std::string steps = value_in(user.groups, "--steps");
    if (steps.empty()) steps = value_in(r.groups, "--steps");
    char* end = nullptr;
    const long budget = std::strtol(steps.c_str(), &end, 10);
    if (steps.empty() || *end != '\0' || budget < 2)
      throw std::runtime_error("--steps " + steps + ": recipe " + r.name +
                               " needs a whole number of steps, at least 2 (its learning rate decays over them)");
    out.insert(out.end(), {"--lr-decay", std::to_string(std::lround(r.lr_decay_from * static_cast<double>(budget))),
                           std::to_string(budget)});
  }
  if (!user.given.count("--out")) {
    std::string seed = value_in(user.groups, "--seed");
    if (seed.empty()) seed = value_in(r.groups, "--seed");
    out.insert(out.end(), {"--out", default_out(r, seed)});
  }
  return out;
}

std::vector<StagePlan> plan_stages(const Recipe& r, const std::vector<std::string>& user_args, const FlagArity& arity) {
  if (!r.staged()) throw std::runtime_error("recipe " + r.name + " has no stages");
  UserWords user = group_words(user_args, arity);
  std::string out, seed;
  long budget = 0;
  UserWords passed;
  for (const auto& g : user.groups) {
    const std::string name = flag_name(g);
    if (name == "--resume" || name == "--teacher-decay")
      throw std::runtime_error(name + ": recipe " + r.name + " sets it itself (each stage resumes the one before); "
                               "train a stage on its own to choose it");
    const std::string v = group_value(g);
    if (name == "--out" || name == "--steps") {
      if (v.empty()) throw std::runtime_error(name + ": give it a value");
      if (name == "--out") out = v;
      if (name == "--steps") {
        char* end = nullptr;
        budget = std::strtol(v.c_str(), &end, 10);
        if (*end != '\0' || budget < static_cast<long>(r.stages.size()))
          throw std::runtime_error("--steps " + v + ": recipe " + r.name + " needs a whole number of at least " +
                                   std::to_string(r.stages.size()) + " (one a stage)");
      }
      continue;
    }
    if (name == "--seed") seed = v;
    passed.groups.push_back(g);
    if (g.front()[0] == '-') passed.given.insert(canonical(name));
  }
  passed.given.insert({"--steps", "--out"});  // the driver's: the stages' own are dropped
  if (seed.empty()) seed = value_in(r.stages.front().groups, "--seed");
  if (out.empty()) out = default_out(r, seed);
  const long total = stages_steps(r);
  if (budget == 0) budget = total;
  std::vector<StagePlan> plans;
  long left = budget;
  for (std::size_t k = 0; k < r.stages.size(); ++k) {
    const RecipeStage& st = r.stages[k];
    StagePlan p;
    p.name = st.name;
    p.out = out + "/" + st.name;
    const long stages_after = static_cast<long>(r.stages.size() - k - 1);
    p.steps = k + 1 == r.stages.size()
                  ? left
                  : std::clamp(std::lround(static_cast<double>(budget) * static_cast<double>(st.steps) /
                                           static_cast<double>(total)),
                               1L, left - stages_after);
    left -= p.steps;
    p.teacher_decay_from = st.teacher_decay_from;
    p.teacher_decay_to = st.teacher_decay_to;
    p.args = expand_groups(st.groups, passed);
    p.args.insert(p.args.end(), {"--steps", std::to_string(p.steps), "--out", p.out});
    plans.push_back(std::move(p));
  }
  return plans;
}

std::vector<std::string> stage_command(const StagePlan& plan, const std::string& checkpoint,
                                       std::uint64_t checkpoint_steps) {
  std::vector<std::string> w = plan.args;
  if (!checkpoint.empty()) w.insert(w.end(), {"--resume", checkpoint});
  if (plan.teacher_decay_to > plan.teacher_decay_from) {
    const auto at = [&](double f) {
      return std::to_string(checkpoint_steps + static_cast<std::uint64_t>(std::lround(f * static_cast<double>(plan.steps))));
    };
    w.insert(w.end(), {"--teacher-decay", at(plan.teacher_decay_from), at(plan.teacher_decay_to)});
  }
  return w;
}

double recipe_rate(const Recipe& r, bool bf16_declined) {
  return bf16_declined && r.steps_per_s_32bit > 0 ? r.steps_per_s_32bit : r.steps_per_s;
}

std::string duration_estimate(const Recipe& r, long steps, int worlds, bool bf16_declined) {
  double s = 0;
  if (r.staged()) {
    const long total = stages_steps(r);
    for (const auto& st : r.stages)  // the later stages reuse the first one's worlds
      s += static_cast<double>(steps) * static_cast<double>(st.steps) / static_cast<double>(total) / st.steps_per_s;
    s += kSecondsPerWorld * worlds;
  } else {
    s = static_cast<double>(steps) / recipe_rate(r, bf16_declined) + kSecondsPerWorld * worlds;
  }
  if (s < 90) return "about " + std::to_string(static_cast<int>(std::lround(s))) + " s";
  return "about " + std::to_string(static_cast<int>(std::lround(s / 60))) + " min";
}

std::string recipe_start_message(const Recipe& r, const std::string& command, long steps, int worlds, bool steps_given,
                                 const std::string& bf16_why) {
  const bool declined = !bf16_why.empty();
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.0f", recipe_rate(r, declined));
  return "orchestrator: recipe " + r.name + ", " + r.method + ": " + r.summary + "\norchestrator: " + command +
         "\norchestrator: " + duration_estimate(r, steps, worlds, declined) + " on a 2-core machine like ours (" + rate +
         " steps/s measured" + (declined ? ", the update in 32 bits: " + bf16_why : std::string()) + ")" +
         (steps_given ? "" : ", while its episodes stay as short as an untrained policy's") + "\n";
}

}  // namespace follow::orchestrator
