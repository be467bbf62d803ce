#pragma once
// Training recipes: named command lines for `orchestrator train`. A recipe is the flags
// that made a policy; the user's own flags override its flags, and scenarios the user
// names join its own. `orchestrator train` with no scenario and no recipe trains the
// default recipe, the one that made the shipped policy; the paper's setup is `--recipe paper`.
#include <functional>
#include <string>
#include <vector>

namespace follow::orchestrator {

struct Recipe {
  std::string name;
  std::string method;   ///< what it is, in words: "imitation of the safe teacher (DAgger)", "A2C from Eq. 1"
  std::string summary;  ///< one line: what it trains on, how long
  /// Its flags, one group a flag with its values; a group without a leading "-" is a
  /// scenario (kept whatever the user names).
  std::vector<std::vector<std::string>> groups;
  double steps_per_s = 0;  ///< training steps a second measured on a 2-core machine
  long typical_steps = 0;  ///< steps it runs when not told otherwise (an episode budget: an estimate)
};

const std::vector<Recipe>& recipes();
/// The recipe `orchestrator train` uses when told neither a recipe nor a scenario.
const Recipe& default_recipe();
/// The recipe of that name; throws std::runtime_error naming the known ones.
const Recipe& find_recipe(const std::string& name);
/// The recipes' names, ", " between them.
std::string recipe_names();

/// How many values follow flag `name` on the command line (0 for a switch); -1 for a
/// name the command does not know.
using FlagArity = std::function<int(const std::string& name)>;

/// `args` (the words after `train`) with the recipe's flags in front: each of its flag
/// groups the user does not give, and its scenarios. Takes "--recipe NAME" (or
/// "--recipe=NAME") out of `args`. Without it, the default recipe applies only when no
/// scenario, --train-worlds or --resume is named; `recipe` tells which applied ("" none).
std::vector<std::string> expand_recipe(const std::vector<std::string>& args, const FlagArity& arity,
                                       std::string& recipe);

/// "about 25 min" for `steps` at the recipe's rate, plus `worlds` generated at about 1.3 s each.
std::string duration_estimate(const Recipe& r, long steps, int worlds);

}  // namespace follow::orchestrator
