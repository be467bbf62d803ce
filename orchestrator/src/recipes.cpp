#include "orchestrator/recipes.hpp"

#include <cctype>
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

}  // namespace

const std::vector<Recipe>& recipes() {
  static const std::vector<Recipe> all = {
      {"imitation", "imitation of the safe teacher (DAgger, the learner driving)",
       "the shipped policy's recipe: 300,000 steps on 200 worlds of rooms-v1's train split, a world drawn each "
       "episode, 8 environments",
       with({{"--train-worlds", "200"}}, kImitation), 100, 300000},
      {"imitation-lookalikes", "imitation of the safe teacher (DAgger, the learner driving)",
       "the recipe of the policy shipped before (IM-mix3): 300,000 steps on three look-alikes of tests 3 and 5 "
       "and an L-shaped room, 8 environments",
       with({{"train_obstacle_colours"}, {"train_randomized_turns"}, {"train_l_room_both_ways"}, {"--allow-lookalikes"}},
            kImitation),
       230, 300000},
      {"paper", "A2C from Eq. 1 (the paper's method, no teacher)",
       "the paper's setup: train_base_square, its 1000 episodes, 8 environments", {{"train_base_square"}}, 210,
       25000},
  };
  return all;
}

const Recipe& default_recipe() { return find_recipe("imitation"); }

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
  std::vector<std::string> user;
  std::set<std::string> given;
  bool named_scenario = false, chosen = false;
  recipe.clear();
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--recipe" || a.rfind("--recipe=", 0) == 0) {
      if (a == "--recipe" && i + 1 >= args.size()) throw std::runtime_error("--recipe: name a recipe");
      recipe = a == "--recipe" ? args[++i] : a.substr(9);
      chosen = true;
      continue;
    }
    user.push_back(a);
    if (a.size() > 1 && a[0] == '-') {
      const std::string name = a.substr(0, a.find('='));
      given.insert(canonical(name));
      const int n = a.find('=') == std::string::npos ? arity(name) : 0;
      for (int k = 0; k < n && i + 1 < args.size() && (args[i + 1].empty() || args[i + 1][0] != '-' ||
                                                       std::isdigit(static_cast<unsigned char>(args[i + 1][1])));
           ++k)
        user.push_back(args[++i]);
    } else {
      named_scenario = true;
    }
  }
  if (!chosen) {
    if (named_scenario || given.count("--train-worlds") || given.count("--resume")) return user;
    recipe = default_recipe().name;
  }
  const Recipe& r = find_recipe(recipe);
  std::vector<std::string> out;
  for (const auto& g : r.groups) {
    if (g.front()[0] == '-' && given.count(canonical(g.front()))) continue;  // the user's own value wins
    out.insert(out.end(), g.begin(), g.end());
  }
  out.insert(out.end(), user.begin(), user.end());
  return out;
}

std::string duration_estimate(const Recipe& r, long steps, int worlds) {
  const double s = static_cast<double>(steps) / r.steps_per_s + 1.3 * worlds;
  if (s < 90) return "about " + std::to_string(static_cast<int>(std::lround(s))) + " s";
  return "about " + std::to_string(static_cast<int>(std::lround(s / 60))) + " min";
}

}  // namespace follow::orchestrator
