// orchestrator: the command users type, in place of roslaunch. It spawns the nodes of an
// environment, gives the run its own DDS domain, sequences episodes (RESET, acknowledged,
// START, wait for the episode's metrics), restarts a node that dies or stops answering and
// runs the interrupted episode again, and leaves a run directory behind.
//
//   orchestrator scenarios
//   orchestrator eval [SCENARIO...|paper|generalization] [--policy P] [--episodes N] [--envs N] [--seed S] [--out DIR]
//   orchestrator train [SCENARIO...] [--steps S] [--envs N] [--resume CHECKPOINT] [training flags]
//   orchestrator demo [SCENARIO] [--policy P] [--realtime 1]
//   orchestrator deploy-check [SCENARIO] [--policy P] [--episodes 10] [--deploy-flags "..."]
//   orchestrator replay RUN_DIR
//   orchestrator bench [--episodes 16] [--envs 1,2,4]
//   orchestrator report RUN_DIR [RUN_DIR...]
// This file is the command line alone: launch.hpp plans the nodes, run.hpp runs them under
// supervisor.hpp, summaries.hpp and run_dir.hpp write and read what a run leaves behind.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "a2c_agent/bf16.hpp"
#include "a2c_agent/config.hpp"
#include "follow_dds/security.hpp"
#include "follow_node/env_link.hpp"
#include "follow_node/shutdown.hpp"
#include "follow_scenario/pool.hpp"
#include "follow_scenario/procedural.hpp"
#include "follow_scenario/scenario.hpp"
#include "orchestrator/bag_episodes.hpp"
#include "orchestrator/bench.hpp"
#include "orchestrator/deploy_check.hpp"
#include "orchestrator/launch.hpp"
#include "orchestrator/procedural.hpp"
#include "orchestrator/recipes.hpp"
#include "orchestrator/staged.hpp"
#include "orchestrator/run.hpp"
#include "orchestrator/run_dir.hpp"
#include "orchestrator/summaries.hpp"

namespace {

namespace fs = std::filesystem;
namespace o = follow::orchestrator;
namespace sc = follow::scenario;

// The scenarios of a training run as one mix: none from a test split, no look-alike
// unless allowed, all with one reward, termination and control period.
std::vector<const sc::Scenario*> training_mix(const std::vector<sc::Scenario>& suite, bool allow_lookalikes) {
  std::vector<const sc::Scenario*> mix;
  for (const auto& s : suite) {
    if (s.tag("split") == "test" || s.tag("split") == "validation")
      throw std::runtime_error("train " + s.name + ": a scenario of the " + s.tag("split") + " split of family " +
                               s.tag("family") + ", held out " +
                               (s.tag("split") == "test" ? "for the final evaluation" : "for choosing between runs") +
                               "; train on its train split (train --train-worlds N)");
    if (!s.derived_from.empty() && !allow_lookalikes)
      throw std::runtime_error("train " + s.name + ": a look-alike of " + s.derived_from_text() + " (derived_from in " +
                               s.file + "); pass --allow-lookalikes to train on it all the same");
    if (const std::string why = o::mix_mismatch(suite.front(), s); !why.empty())
      throw std::runtime_error("train " + suite.front().name + " " + s.name +
                               ": a mix shares one reward, termination and control period, and " + why);
    mix.push_back(&s);
  }
  return mix;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"orchestrator: runs the person-following graph per scenario and reports"};
  app.require_subcommand(1);
  auto* scenarios = app.add_subcommand("scenarios", "list the scenarios");
  auto* eval = app.add_subcommand("eval", "evaluate a policy on a scenario");
  auto* train = app.add_subcommand("train", "train the A2C agent on a scenario");
  auto* demo = app.add_subcommand("demo", "one episode in real time, for watching with rviz2 and ros2 topic");
  std::vector<std::string> scenario_names;
  std::string policy, out;
  bool sample = false;
  int episodes = 0;
  long steps = 0;
  std::optional<std::uint64_t> seed;
  double heartbeat_timeout = 10.0;
  double stall_timeout = 60.0;
  int envs = 0;
  double realtime = 0.0;
  for (CLI::App* sub : {eval, demo}) {
    sub->add_option("--policy", policy,
                    o::baseline_policy_list(" | ") + " | a policy file written by train (default: the shipped policy, " +
                        o::kShippedPolicyName + ")");
    sub->add_flag("--sample", sample, "a learned policy draws its actions from its distribution (default: greedy)");
    sub->add_option("--realtime", realtime, "sim_bridge steps on its own at this real-time factor (demo: 1)")
        ->check(CLI::Range(0.0, 1000.0));
  }
  double oracle_lead = 0.0;
  for (CLI::App* sub : {eval, demo})
    sub->add_option("--oracle-lead", oracle_lead,
                    "--policy oracle or safe-oracle: with the person close and nearly straight ahead, turn toward where "
                    "they will be this many seconds on (0: the plain oracle; --teacher-lead of train)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 5.0));
  bool record = false;
  for (CLI::App* sub : {eval, demo})
    sub->add_flag("--record", record,
                  "record every environment's topics as a ROS 2 bag (MCAP storage) in the run directory's bag/, "
                  "for ros2 bag play, Foxglove or rviz2");
  eval->add_option("scenarios", scenario_names,
                   "scenario names or files, 'paper' for the paper's five tests (default), or 'generalization' for "
                   "the held-out suite: procedural test worlds, then the five tests with fresh seeds, then with the "
                   "robot's speed and the action duration varied");
  int worlds = 50;
  eval->add_option("--worlds", worlds, "generalization: held-out worlds of the family's test split")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  std::string family_name = "rooms-v1";
  eval->add_option("--family", family_name, "generalization: the procedural family whose test split is held out")
      ->capture_default_str();
  std::string held_split = "test";
  eval->add_option("--split", held_split,
                   "generalization: test (its worlds, then the five tests: for a final recipe, once) or validation "
                   "(its worlds alone: for choosing between runs)")
      ->capture_default_str()
      ->check(CLI::IsMember({"test", "validation"}));
  train->add_option("scenarios", scenario_names,
                    "scenario name or file (default: train_base_square, or none with --train-worlds); several train "
                    "on a mix, environment k running the (k mod n)th, with the first one's reward and termination");
  int train_worlds = 0;
  train->add_option("--train-worlds", train_worlds,
                    "train on the first N worlds of the procedural family's train split (--family), generated into "
                    "the run directory; each episode plays one drawn from them (and from the scenarios named)")
      ->check(CLI::Range(1, 10000));
  train->add_option("--family", family_name, "--train-worlds: the procedural family")->capture_default_str();
  demo->add_option("scenario", scenario_names, "scenario name or file (default: test_base_square)")->expected(0, 1);
  for (CLI::App* sub : {eval, train, demo}) {
    sub->add_option("--episodes", episodes, "episodes (default: the scenario's)")->check(CLI::Range(1, 1000000));
    sub->add_option("--seed", seed, "run seed (default: the scenario's)");
    sub->add_option("--out", out, "run directory (default: runs/SCENARIO-POLICY-seedS)");
    sub->add_option("--envs", envs, "environment instances side by side, under /env0 ... /envN-1 (default: eval 1, train 8)")
        ->check(CLI::Range(1, 64));
    sub->add_option("--heartbeat-timeout", heartbeat_timeout, "s of silence before a node is restarted")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 3600.0));
    sub->add_option("--stall-timeout", stall_timeout,
                    "s a running episode may go without a step (its nodes alive) before it runs again")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 3600.0));
  }
  train->add_option("--steps", steps, "stop after this many environment steps as well")->check(CLI::Range(1L, 1000000000L));
  std::string recipe_name, expanded_command;
  bool allow_lookalikes = false;
  train->add_flag("--allow-lookalikes", allow_lookalikes,
                  "train on scenarios shaped after the paper's tests (derived_from in their files); what such a "
                  "policy scores on those tests says little about worlds it has not seen");
  bool safe_teacher = false;
  train->add_flag("--safe-teacher", safe_teacher,
                  "learning only: the teacher keeps clear of the walls and obstacles of each environment's world "
                  "(the plain oracle knows nothing of them)");
  follow::a2c::TrainingOptions learner;
  follow::a2c::add_training_flags(*train, learner);
  auto* replay = app.add_subcommand("replay", "play a run's logged actions again and check its observation hashes");
  std::string replay_dir;
  replay->add_option("run_dir", replay_dir,
                     "the run directory to replay, or a bag recorded with --record (its directory, e.g. RUN/bag)")
      ->required()
      ->check(CLI::ExistingDirectory);
  replay->add_option("--out", out, "run directory of the replay (default: RUN_DIR-replay)");
  replay->add_option("--envs", envs, "environment instances side by side")->check(CLI::Range(1, 64));
  auto* bench = app.add_subcommand("bench", "every performance figure of the workspace, as a table and JSON");
  std::string bench_envs = "1,2,4";
  bench->add_option("--episodes", episodes, "episodes of test_base_square per environment count, oracle and the shipped policy (default 16)")
      ->check(CLI::Range(1, 100000));
  bench->add_option("--envs", bench_envs, "environment counts to step through DDS")->capture_default_str();
  bench->add_option("--out", out, "folder for the runs and bench.json (default: runs/bench)");
  long bench_train_steps = 4000;
  bench->add_option("--train-steps", bench_train_steps, "environment steps of the training it times")
      ->capture_default_str()
      ->check(CLI::Range(100L, 10000000L));
  auto* deploy_check = app.add_subcommand(
      "deploy-check", "a policy in follow_deploy, live against the simulator in real time on TIAGo's topics, beside "
                      "its lockstep evaluation on the same episodes");
  std::string deploy_scenario = "test_base_square", deploy_flags;
  deploy_check->add_option("scenario", deploy_scenario, "scenario name or file")->capture_default_str();
  deploy_check->add_option("--policy", policy, "a policy file (default: the shipped policy)");
  deploy_check->add_option("--episodes", episodes, "episodes of each run (default 10)")->check(CLI::Range(1, 100000));
  deploy_check->add_option("--seed", seed, "run seed (default: the scenario's)");
  deploy_check->add_option("--out", out, "folder for both runs (default: runs/deploy-check-SCENARIO)");
  std::string camera_size = "640x480";
  deploy_check->add_option("--camera", camera_size, "the simulated camera's image, WxH (at most 640x480)")
      ->capture_default_str();
  deploy_check->add_option("--deploy-flags", deploy_flags, "more follow_deploy flags, in one string (e.g. \"--lost-steps 0\")");
  auto* keystore = app.add_subcommand("keystore", "DDS-Security keystores in SROS2's layout");
  keystore->require_subcommand(1);
  auto* keystore_create = keystore->add_subcommand("create", "a new keystore: its CA, governance and enclaves");
  std::string keystore_dir;
  follow::dds::KeystoreOptions keystore_options;
  keystore_create->add_option("dir", keystore_dir, "the keystore directory to create (new or empty)")->required();
  keystore_create->add_option("--enclave", keystore_options.enclaves,
                              "an enclave to create, as ROS_SECURITY_ENCLAVE_OVERRIDE names it (repeat it; default: /, "
                              "the one every node uses unless told otherwise)")
      ->take_all();
  keystore_create->add_option("--days", keystore_options.days, "days the certificates and permissions are valid")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 36500.0));
  auto* report = app.add_subcommand("report", "rebuild summary.json and report.md of a run directory");
  std::vector<std::string> report_dirs;
  report->add_option("run_dir", report_dirs,
                     "run directory, a suite's folder of them, or several generalization suites' folders to compare "
                     "side by side")
      ->required()
      ->check(CLI::ExistingDirectory);
  auto* exits = app.add_subcommand(
      "exits", "play a run's (or a suite's runs') logged episodes again on ground truth: where the person left the "
               "view, and what the policy and the teacher did then (DIR/exits.md, DIR/exits.csv)");
  std::string exits_dir;
  double exits_clearance = 0.42;
  exits->add_option("run_dir", exits_dir, "run directory, or a folder of them (a suite)")
      ->required()
      ->check(CLI::ExistingDirectory);
  exits->add_option("--teacher-clearance", exits_clearance, "m the safe teacher keeps from walls and obstacles")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 5.0));
  double exits_lead = 0.0;
  exits->add_option("--teacher-lead", exits_lead, "the teacher's lead, s (train --teacher-lead)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 5.0));
  std::string compare_out;
  report->add_option("--out", compare_out, "with several generalization suites: the Markdown file to write (default: print)");
  train->add_option("--recipe", recipe_name,
                    "a named training command (" + o::recipe_names() + "); the flags given beside it override its own, and "
                    "scenarios named join its own (default, with no scenario, --train-worlds or --resume named: " +
                    o::default_recipe().name + ")");
  // A recipe is its flags in front of the user's: expand it before parsing.
  std::vector<std::string> cli_words(argv, argv + argc);
  if (argc > 1 && cli_words[1] == "train") {
    try {
      const std::vector<std::string> rest(cli_words.begin() + 2, cli_words.end());
      const o::FlagArity arity = [&](const std::string& flag) {
        const CLI::Option* opt = train->get_option_no_throw(flag);
        return opt ? opt->get_items_expected_min() : -1;
      };
      const auto expanded = o::expand_recipe(rest, arity, recipe_name);
      // A staged recipe runs each stage as a train command of its own (help is CLI11's).
      const bool help = std::any_of(rest.begin(), rest.end(), [](const std::string& w) { return w == "-h" || w == "--help"; });
      if (!recipe_name.empty() && !help) {
        const o::Recipe& r = o::find_recipe(recipe_name);
        if (r.staged()) return o::run_staged_recipe(r, expanded, arity);
      }
      cli_words.resize(2);
      cli_words.insert(cli_words.end(), expanded.begin(), expanded.end());
      for (const auto& w : cli_words) expanded_command += (expanded_command.empty() ? "" : " ") + w;
      expanded_command = "orchestrator" + expanded_command.substr(cli_words[0].size());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "orchestrator: %s\n", e.what());
      return 2;
    }
  }
  std::vector<char*> parsed_argv;
  for (auto& w : cli_words) parsed_argv.push_back(w.data());
  CLI11_PARSE(app, static_cast<int>(parsed_argv.size()), parsed_argv.data());

  try {
    if (*scenarios) {
      for (const auto& dir : sc::scenario_search_path())
        for (const auto& f : sc::list_scenario_files(dir)) {
          const auto s = sc::load_scenario(f);
          const std::string note = s.derived_from.empty() ? "" : "  LOOK-ALIKE of " + s.derived_from_text();
          std::printf("%-24s %5d episodes  %s%s\n", s.name.c_str(), s.episodes, f.c_str(), note.c_str());
        }
      return 0;
    }
    if (*report) return o::report_dirs(report_dirs, compare_out);
    if (*exits) return o::write_exits(exits_dir, exits_clearance, exits_lead);
    if (*keystore) {
      follow::dds::create_keystore(keystore_dir, keystore_options);
      for (const auto& e : keystore_options.enclaves) follow::dds::check_enclave(keystore_dir, e);
      std::printf("keystore %s: enclave(s)", keystore_dir.c_str());
      for (const auto& e : keystore_options.enclaves) std::printf(" %s", e.c_str());
      std::printf(" (valid %.0f days); run with\n  export ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Enforce "
                  "ROS_SECURITY_KEYSTORE=%s\n",
                  keystore_options.days, fs::absolute(keystore_dir).c_str());
      return 0;
    }
    if (*deploy_check) {
      const auto s = sc::load_scenario(sc::resolve_scenario(deploy_scenario));
      o::DeployCheckSettings d;
      d.policy_file = fs::absolute(policy.empty() ? o::shipped_policy() : policy).string();
      if (!fs::is_regular_file(d.policy_file)) throw std::runtime_error("--policy " + policy + ": no such policy file");
      o::check_policy_file(d.policy_file);
      d.episodes = episodes > 0 ? episodes : 10;
      d.seed = seed.value_or(s.seed);
      d.out = out.empty() ? fs::path("runs") / ("deploy-check-" + s.name) : fs::path(out);
      if (std::sscanf(camera_size.c_str(), "%dx%d", &d.width, &d.height) != 2 || d.width < 16 || d.width > 640 ||
          d.height < 16 || d.height > 480)
        throw std::runtime_error("--camera " + camera_size + ": not WxH within 16x16 and 640x480");
      std::istringstream words(deploy_flags);
      for (std::string w; words >> w;) d.deploy_flags.push_back(w);
      follow::node::install_shutdown_handlers();
      return o::run_deploy_check(s, d);
    }
    if (*bench) return o::run_bench(episodes > 0 ? episodes : 16, bench_envs, bench_train_steps, out.empty() ? "runs/bench" : out);
    fs::path replay_log;  // the episode log the replay plays and is compared with
    if (*replay && o::is_bag(replay_dir)) {
      // A bag: its episodes as the run's log would have them, then the scenario they name.
      const fs::path from(replay_dir);
      const auto bag = o::bag_episodes(from);
      if (bag.episodes.empty()) throw std::runtime_error(from.string() + ": no finished episode in the bag to replay");
      if (bag.scenarios.size() != 1 || bag.seeds.size() != 1)
        throw std::runtime_error(from.string() + ": the bag's episodes play " + std::to_string(bag.scenarios.size()) +
                                 " scenarios with " + std::to_string(bag.seeds.size()) +
                                 " seeds; replay plays one scenario's runs only");
      scenario_names = {*bag.scenarios.begin()};
      seed = *bag.seeds.begin();
      episodes = static_cast<int>(bag.episodes.rbegin()->first) + 1;
      if (out.empty()) out = fs::absolute(from).lexically_normal().string() + "-replay";
      if (fs::exists(fs::path(out) / "episodes.csv"))
        throw std::runtime_error((fs::path(out) / "episodes.csv").string() + " exists: choose a new --out");
      fs::create_directories(out);
      replay_log = fs::absolute(fs::path(out) / "bag_episodes.jsonl");
      fs::remove(replay_log);
      follow::episode::EpisodeLog log(replay_log.string());
      for (const auto& [e, r] : bag.episodes) log.append(r);
      std::fprintf(stderr, "replay: %zu finished episodes in %s (%llu messages%s), scenario %s\n", bag.episodes.size(),
                   from.c_str(), static_cast<unsigned long long>(bag.messages),
                   bag.complete ? "" : "; the file stops short, as a killed recorder leaves it", scenario_names.front().c_str());
    } else if (*replay) {
      const fs::path from(replay_dir);
      replay_log = fs::absolute(from / "actions.jsonl");
      const o::RunConfig config = o::read_config(from);
      if (config.scenario.find('+') != std::string::npos)
        throw std::runtime_error((from / "config.json").string() + ": a run of several scenarios; replay plays one scenario's runs only");
      const auto logged = follow::node::read_episode_log((from / "actions.jsonl").string());
      if (logged.empty()) throw std::runtime_error((from / "actions.jsonl").string() + ": no finished episode to replay");
      scenario_names = {config.scenario_file};
      seed = config.seed;
      episodes = static_cast<int>(logged.rbegin()->first) + 1;
      if (out.empty()) out = from.string() + "-replay";
    }
    // Everything is checked before anything is spawned.
    const bool training = train->parsed();
    if (demo->parsed()) {
      if (realtime == 0.0) realtime = 1.0;
      if (episodes == 0) episodes = 1;
    }
    if (scenario_names.empty() && !(training && train_worlds > 0))
      scenario_names = {training ? "train_base_square" : eval->parsed() ? "paper" : "test_base_square"};
    std::vector<std::string> names;
    bool generalization = false;
    for (const auto& n : scenario_names) {
      if (n == "paper") {
        names.insert(names.end(), std::begin(o::kPaperTests), std::end(o::kPaperTests));
      } else if (n == "generalization" && eval->parsed()) {
        generalization = true;  // its scenarios are written once the run directory is known
      } else {
        names.push_back(n);
      }
    }
    if (generalization && !names.empty())
      throw std::runtime_error("eval generalization is a suite of its own: name no other scenario with it");
    if (training && !recipe_name.empty()) {
      const o::Recipe& r = o::find_recipe(recipe_name);
      const long budget = steps > 0 ? steps : r.typical_steps;
      const int to_make = o::train_worlds_cached(family_name, train_worlds) ? 0 : train_worlds;
      // A recipe asking for bfloat16 trains at its 32-bit rate where the learner will decline it.
      const std::string bf16_why = r.steps_per_s_32bit > 0 ? follow::a2c::bf16_unavailable() : "";
      std::fputs(o::recipe_start_message(r, expanded_command, budget, to_make, steps > 0, bf16_why).c_str(), stderr);
    }
    if (envs == 0) envs = training ? 8 : 1;
    std::vector<sc::Scenario> suite;
    for (const auto& n : names) suite.push_back(sc::load_scenario(sc::resolve_scenario(n)));
    // Training on a family's train split: its worlds in the run directory, and a pool of
    // them (with the scenarios named) from which each episode draws its own.
    o::ScenarioDraw draw;
    fs::path pool_dir;
    if (training && train_worlds > 0) {
      // The learner's options first: bad flags must not cost the worlds' generation.
      follow::a2c::TrainingOptions check = learner;
      if (safe_teacher) check.teacher_pool = "pool.txt";
      if (const std::string why = follow::a2c::check_training_options(check); !why.empty()) throw std::runtime_error(why);
      if (!suite.empty()) (void)training_mix(suite, allow_lookalikes);
      const sc::Family family = sc::load_family(sc::resolve_family(family_name));
      const sc::Split& split = sc::find_split(family, "train");
      draw.label = family.name + "-train-" + std::to_string(train_worlds);
      if (!seed) seed = 1;
      pool_dir = out.empty() ? fs::path("runs") / (draw.label + "-a2c-train-seed" + std::to_string(*seed)) : fs::path(out);
      if (fs::exists(pool_dir / "episodes.csv"))
        throw std::runtime_error((pool_dir / "episodes.csv").string() + " exists: choose a new --out (a run directory holds one run)");
      std::vector<std::string> files;
      const fs::path worlds_dir = pool_dir / "worlds";
      if (fs::exists(worlds_dir / "index.csv")) {  // made by an earlier try of this run: the same files
        files = sc::list_scenario_files(worlds_dir.string());
        if (files.size() != static_cast<std::size_t>(train_worlds))
          throw std::runtime_error(worlds_dir.string() + " holds " + std::to_string(files.size()) + " worlds, not --train-worlds " +
                                   std::to_string(train_worlds) + ": choose a new --out");
        std::fprintf(stderr, "orchestrator: %zu train worlds of %s already in %s\n", files.size(), family.name.c_str(), worlds_dir.c_str());
      } else {
        std::fprintf(stderr, "orchestrator: writing %d worlds of %s's train split (from seed %llu, any seed without a feasible draw skipped) to %s, each checked with the oracle (about %.1f s a world here; seconds in all from the world cache)\n",
                     train_worlds, family.name.c_str(), static_cast<unsigned long long>(split.first), worlds_dir.c_str(), o::kSecondsPerWorld);
        files = o::generate_split_cached(family, "train", split.first, train_worlds, worlds_dir.string(),
                                         o::world_cache_dir(), false, true);
      }
      for (const auto& f : files) suite.push_back(sc::load_scenario(f));
      std::vector<std::string> pool_files, pool_names;
      for (const auto& member : suite) {
        pool_files.push_back(member.file);
        pool_names.push_back(member.name);
      }
      draw = o::share_out(pool_files, pool_names, envs, pool_dir, draw.label);
    }
    // Training on several scenarios is one run of their mix; an evaluation of several, a suite.
    std::vector<const sc::Scenario*> mix;
    if (training) mix = training_mix(suite, allow_lookalikes);
    if (!draw.empty()) mix.resize(1);  // every environment starts in the first, then plays what is drawn
    o::RunSettings settings;
    settings.train = training;
    settings.step_budget = steps;
    if (training) {
      policy = o::training_method(learner);  // what the run trains by, in its progress and reports
      if (mix.size() > static_cast<std::size_t>(envs))
        throw std::runtime_error("train: " + std::to_string(mix.size()) +
                                 " scenarios need at least as many environments (--envs " + std::to_string(envs) + ")");
      if (safe_teacher && draw.empty()) learner.teacher_worlds = o::world_files(mix, envs);
      if (safe_teacher && !draw.empty()) learner.teacher_pool = draw.all_file;
      if (const std::string why = follow::a2c::check_training_options(learner); !why.empty())
        throw std::runtime_error(why);
      if (!learner.resume.empty()) settings.first_episode = o::checkpoint_episodes(learner.resume);
    } else if (*replay) {
      policy = "replay";
      settings.plan.replay_actions = replay_log.string();
    } else if (std::find(o::kBaselinePolicies.begin(), o::kBaselinePolicies.end(), policy) ==
               o::kBaselinePolicies.end()) {
      if (policy.empty()) policy = o::shipped_policy();
      if (!fs::is_regular_file(policy))
        throw std::runtime_error("--policy " + policy +
                                 ": no such policy file (" + o::baseline_policy_list(", ") + ", or a file written by train)");
      settings.plan.policy_file = fs::absolute(policy).string();
      o::check_policy_file(settings.plan.policy_file);
      settings.plan.sample = sample;
      policy = o::policy_method(policy) + ":" + fs::path(policy).filename().string() + (sample ? " (sampled)" : "");
    } else {
      settings.plan.kind = policy;
    }
    if (oracle_lead > 0.0) {
      if (settings.plan.kind != "oracle" && settings.plan.kind != "safe-oracle")
        throw std::runtime_error("--oracle-lead: only with --policy oracle or safe-oracle");
      settings.plan.oracle_lead = oracle_lead;
    }
    const std::string label =
        training ? "a2c-train" : (settings.plan.policy_file.empty() ? policy : sample ? "a2c-sampled" : "a2c");
    // One run directory a scenario; a suite's runs lie in one folder with its own report.
    const fs::path suite_dir =
        out.empty() ? fs::path("runs") / ((generalization ? (held_split == "test" ? "generalization-" : "validation-") : "suite-") + label)
                    : fs::path(out);
    std::vector<o::LabelledRun> labels;  // the generalization suite's, a run each
    if (generalization) {
      if (fs::exists(suite_dir / "summary.json"))
        throw std::runtime_error((suite_dir / "summary.json").string() + " exists: choose a new --out");
      labels = o::generalization_scenarios(family_name, worlds, suite_dir, suite, held_split);
    }
    const bool several = !training && suite.size() > 1;
    auto dir_of = [&](const std::string& name, std::uint64_t scenario_seed) {
      if (!pool_dir.empty()) return pool_dir;
      if (several) return suite_dir / name;
      return out.empty() ? fs::path("runs") / (name + "-" + label + "-seed" + std::to_string(seed.value_or(scenario_seed)))
                         : fs::path(out);
    };
    // The runs to make: a scenario each, or a training run of them all.
    std::vector<std::vector<const sc::Scenario*>> runs;
    if (training) {
      runs.push_back(mix);
    } else {
      for (const auto& s : suite) runs.push_back({&s});
    }
    for (const auto& r : runs)
      if (const fs::path csv = dir_of(o::mix_name(r), r.front()->seed) / "episodes.csv"; fs::exists(csv))
        throw std::runtime_error(csv.string() + " exists: choose a new --out (a run directory holds one run)");
    const int domain = o::claim_domain();
    follow::node::install_shutdown_handlers();
    settings.policy = policy;
    if (oracle_lead > 0.0) {  // said in config.json and the reports; the folder keeps the plain name
      char lead[48];
      std::snprintf(lead, sizeof lead, " (lead %g s)", oracle_lead);
      settings.policy += lead;
    }
    settings.realtime = realtime;
    settings.envs = envs;
    settings.domain = domain;
    settings.heartbeat_timeout = heartbeat_timeout;
    settings.stall_timeout = stall_timeout;
    settings.draw = draw;
    std::vector<o::RunSummary> done;
    int rc = 0;
    for (const auto& members : runs) {  // what differs between a suite's runs
      const auto& scenario = *members.front();
      const std::string name = draw.empty() ? o::mix_name(members) : draw.label;
      o::RunSettings run_settings = settings;
      run_settings.episodes = episodes > 0 ? episodes : scenario.episodes;
      run_settings.seed = seed.value_or(scenario.seed);
      run_settings.dir = dir_of(name, scenario.seed);
      if (record) run_settings.record = run_settings.dir / "bag";
      if (training) {  // the learner's options in one file of the run directory
        fs::create_directories(run_settings.dir);
        learner.seed = run_settings.seed;
        run_settings.plan.agent_config = fs::absolute(run_settings.dir / "agent_config.json").string();
        follow::a2c::write_training_options(run_settings.plan.agent_config, learner);
        std::ofstream(run_settings.dir / "command.txt") << (expanded_command.empty() ? "orchestrator train" : expanded_command) << "\n";
      }
      std::fprintf(stderr, "orchestrator: %s, policy %s, %d episodes, %d env(s), seed %llu, DDS domain %d, run directory %s\n",
                   name.c_str(), policy.c_str(), run_settings.episodes, envs,
                   static_cast<unsigned long long>(run_settings.seed), domain, run_settings.dir.c_str());
      o::Run run(members, run_settings);
      rc = run.execute();
      done.push_back(run.summary());
      if (rc != 0) break;
    }
    if (generalization) {
      for (std::size_t i = 0; i < done.size(); ++i) labels[i].summary = done[i];
      labels.resize(done.size());
      o::write_generalization_report(suite_dir, labels);
    } else if (several) {
      o::write_suite_report(suite_dir, done);
    }
    if (rc != 0 || !*replay) return rc;
    return o::compare_replay(replay_log, dir_of(suite.front().name, suite.front().seed) / "actions.jsonl");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orchestrator: %s\n", e.what());
    return 2;
  }
}
