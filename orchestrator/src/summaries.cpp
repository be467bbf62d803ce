#include "orchestrator/summaries.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>

#include "follow_dds/process.hpp"
#include "follow_node/env_link.hpp"
#include "follow_scenario/procedural.hpp"
#include "orchestrator/launch.hpp"
#include "orchestrator/plots.hpp"
#include "orchestrator/procedural.hpp"
#include "orchestrator/run_dir.hpp"
#include "reward_monitor/episode_csv.hpp"

namespace follow::orchestrator {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::vector<reward::EpisodeMetrics> read_episodes(const fs::path& dir) {
  auto csv = reward::read_episode_csv((dir / "episodes.csv").string());
  for (const auto& p : csv.problems) std::fprintf(stderr, "orchestrator: %s\n", p.c_str());
  return std::move(csv.episodes);
}

std::vector<reward::EpisodeMetrics> latest_attempts(const std::vector<reward::EpisodeMetrics>& all) {
  std::map<std::uint32_t, reward::EpisodeMetrics> latest;
  for (const auto& e : all) {
    auto it = latest.find(e.id.episode);
    if (it == latest.end() || e.id.attempt >= it->second.id.attempt) latest[e.id.episode] = e;
  }
  std::vector<reward::EpisodeMetrics> episodes;
  for (const auto& [index, e] : latest) episodes.push_back(e);
  return episodes;
}

namespace {

// A suite's summary.json: one run's summary a line, in an array.
void write_summary_array(const fs::path& dir, const std::vector<RunSummary>& rows) {
  std::ofstream js(dir / "summary.json");
  js << "[";
  for (std::size_t i = 0; i < rows.size(); ++i) js << (i ? ",\n" : "") << to_json(rows[i]);
  js << "]\n";
}

void write_plots(const fs::path& dir, const std::string& scenario, const std::string& policy,
                        const std::vector<reward::EpisodeMetrics>& finished,
                        const std::vector<reward::EpisodeMetrics>& episodes) {
  fs::create_directories(dir / "plots");
  std::vector<double> index, reward, length;
  for (const auto& e : episodes) {
    index.push_back(e.id.episode);
    reward.push_back(e.accumulated_reward);
    length.push_back(e.length);
  }
  const std::string what = scenario + ", " + policy + ": ";
  Series r{"episodes", index, reward};
  r.points = true;
  Series l{"episodes", index, length};
  l.points = true;
  Series ra{"mean of 10", index, moving_average(reward, 10), 214, 39, 40};
  Series la{"mean of 10", index, moving_average(length, 10), 214, 39, 40};
  write_plot((dir / "plots" / "episodes.png").string(),
                {Panel{what + "accumulated reward per episode", "episode", "accumulated reward", {r, ra}},
                 Panel{what + "episode length", "episode", "steps", {l, la}}});
  if (!fs::exists(dir / "agent" / "train_log.csv")) return;
  std::vector<double> steps, rew, len, failed;
  double total = 0;
  for (const auto& e : finished) {  // the order they finished in
    total += e.length;
    steps.push_back(total);
    rew.push_back(e.accumulated_reward);
    len.push_back(e.length);
    failed.push_back(e.failed ? 1.0 : 0.0);
  }
  Series tr{"episodes", steps, rew, 160, 160, 160};
  tr.points = true;
  write_plot(
      (dir / "plots" / "training.png").string(),
      {Panel{what + "training: accumulated reward", "environment steps", "accumulated reward",
                {tr, Series{"mean of 50", steps, moving_average(rew, 50)}}},
       Panel{what + "training: episode length", "environment steps", "steps",
                {Series{"mean of 50", steps, moving_average(len, 50)}}},
       Panel{what + "training: failure rate", "environment steps", "failed share",
                {Series{"mean of 50", steps, moving_average(failed, 50), 214, 39, 40}}}});
}

void write_clip(const fs::path& dir) {
  if (!fs::exists(dir / "actions.jsonl") || !fs::exists(dir / "config.json")) return;
  const auto log = node::read_episode_log((dir / "actions.jsonl").string());
  if (log.empty()) return;
  const RunConfig config = read_config(dir);
  const auto& [episode, record] = *log.begin();
  const fs::path frames = dir / "plots" / ("clip_episode_" + std::to_string(episode));
  const fs::path strip = dir / "plots" / ("clip_episode_" + std::to_string(episode) + ".png");
  const fs::path video = dir / "plots" / ("clip_episode_" + std::to_string(episode) + ".avi");
  proc::SpawnOptions o;
  o.log_file = (dir / "logs" / "sim_frames.log").string();
  proc::Child clip({find_executable("sim_bridge", "sim_frames"), config.scenario_file,
                            "--out", frames.string(), "--actions", (dir / "actions.jsonl").string(), "--episode",
                            std::to_string(episode), "--every", "5", "--strip", strip.string(), "--video", video.string()},
                           o);
  const auto st = clip.wait_for(120s);
  if (!st || !st->ok()) throw std::runtime_error("the episode clip failed; see " + o.log_file);
  fs::remove_all(frames);  // the strip holds them
}

void write_worst_sheet(const fs::path& dir, const std::vector<LabelledRun>& runs) {
  std::vector<std::string> files, captions;
  for (const auto* r : worst_worlds(runs, 8)) {
    files.push_back((dir / "worlds" / (r->summary.scenario + ".yaml")).string());
    captions.push_back(r->summary.scenario + ": " + std::to_string(r->summary.failures) + "/" +
                       std::to_string(r->summary.episodes) + " failed");
  }
  if (files.empty()) return;
  fs::create_directories(dir / "plots");
  write_scenario_sheet(files, captions, (dir / "plots" / "worst_worlds.png").string(), 4);
}

// The run's turns, from its action log, over the episodes of `episodes` (each its latest
// attempt) that the log holds; none where it kept no log or the log cannot be read.
TurnReversals read_turns(const fs::path& dir, const std::vector<reward::EpisodeMetrics>& episodes) {
  TurnReversals t;
  const fs::path log = dir / "actions.jsonl";
  if (!fs::exists(log)) return t;
  try {
    const auto records = node::read_episode_log(log.string());
    for (const auto& e : episodes) {
      const auto it = records.find(e.id.episode);
      if (it == records.end() || it->second.attempt != e.id.attempt) continue;
      count_turns(t, it->second.actions, e.failed && e.cause == episode::Cause::kPersonLost);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orchestrator: %s (its turns left out of the report)\n", e.what());
    return {};
  }
  return t;
}

}  // namespace

RunSummary summarise_run(const fs::path& dir, const std::string& scenario, const std::string& policy, int retried) {
  const auto all = read_episodes(dir);
  const auto episodes = latest_attempts(all);
  auto summary = summarise(scenario, policy, episodes, retried);
  summary.turns = read_turns(dir, episodes);
  std::ofstream(dir / "summary.json") << to_json(summary) << "\n";
  const std::string report = to_markdown(summary, "Run directory: " + dir.string() + ".");
  std::ofstream(dir / "report.md") << report;
  std::printf("%s", report.c_str());
  try {
    write_plots(dir, scenario, policy, all, episodes);
    write_clip(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orchestrator: %s\n", e.what());  // the report stands without them
  }
  return summary;
}

RunSummary read_summary(const fs::path& dir) {
  const RunConfig c = read_config(dir);
  const auto episodes = latest_attempts(read_episodes(dir));
  RunSummary s = summarise(c.scenario, c.policy, episodes, count_retries((dir / "run_log.jsonl").string()));
  s.turns = read_turns(dir, episodes);
  return s;
}

RunSummary summarise_dir(const fs::path& dir) {
  const RunConfig c = read_config(dir);
  return summarise_run(dir, c.scenario, c.policy, count_retries((dir / "run_log.jsonl").string()));
}

void write_suite_report(const fs::path& dir, const std::vector<RunSummary>& rows) {
  const std::string policy = rows.empty() ? std::string() : rows.front().policy;
  const std::string report = suite_markdown(rows, "Run directory: " + dir.string() + "; one folder a test.");
  std::ofstream(dir / "report.md") << report;
  write_summary_array(dir, rows);
  std::printf("\n%s", report.c_str());
  try {
    std::vector<double> x, ours, paper;
    std::vector<Series> series;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      x.push_back(static_cast<double>(i + 1));
      ours.push_back(rows[i].failure_rate);
      series.push_back(Series{i == 0 ? "95% interval" : "", {i + 1.0, i + 1.0},
                                 {rows[i].failure_rate_95.low, rows[i].failure_rate_95.high}, 150, 150, 150});
      if (const auto pr = paper_failure_rate(rows[i].scenario)) paper.push_back(*pr);
    }
    Series ours_s{"this policy", x, ours, 31, 119, 180};
    ours_s.points = true;
    series.push_back(ours_s);
    if (paper.size() == x.size()) {
      Series paper_s{"the paper", x, paper, 214, 39, 40};
      paper_s.points = true;
      series.push_back(paper_s);
    }
    fs::create_directories(dir / "plots");
    std::string tests;
    for (std::size_t i = 0; i < rows.size(); ++i) {  // test_rotated_rectangle: "2 rotated"
      std::string name = rows[i].scenario;
      if (name.rfind("test_", 0) == 0) name = name.substr(5);
      tests += (i ? ", " : "") + std::to_string(i + 1) + " " + name.substr(0, name.find('_'));
    }
    write_plot((dir / "plots" / "suite.png").string(),
                  {Panel{policy + ": failure rate per test", "test (" + tests + ")", "failure rate", series}});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orchestrator: %s\n", e.what());  // the report stands without it
  }
}

std::vector<LabelledRun> generalization_scenarios(const std::string& family_name, int worlds, const fs::path& dir,
                                                  std::vector<scenario::Scenario>& suite, const std::string& split) {
  namespace sc = scenario;
  if (split != "test" && split != "validation")
    throw std::runtime_error("generalization --split " + split + ": test or validation (the train split is trained on)");
  const sc::Family family = sc::load_family(sc::resolve_family(family_name));
  const sc::Split& held = sc::find_split(family, split);
  std::fprintf(stderr, "orchestrator: generalization: writing %d %s worlds of %s (%s split %llu-%llu) to %s\n", worlds,
               split == "test" ? "held-out" : "validation", family.name.c_str(), split.c_str(),
               static_cast<unsigned long long>(held.first),
               static_cast<unsigned long long>(held.first + static_cast<std::uint64_t>(worlds) - 1),
               (dir / "worlds").c_str());
  std::vector<LabelledRun> labels;
  for (const auto& f : generate_split_cached(family, split, held.first, worlds, (dir / "worlds").string(), world_cache_dir())) {
    suite.push_back(sc::load_scenario(f));
    labels.push_back({{}, "worlds", "", suite.back().tags});
  }
  if (split == "validation") return labels;  // the paper's tests are tests: never chosen on
  fs::create_directories(dir / "variants");
  for (const char* group : {"fresh", "varied"}) {
    for (const char* test_name : kPaperTests) {
      const sc::Scenario original = sc::load_scenario(sc::resolve_scenario(test_name));
      sc::ScenarioVariant v;
      v.name = std::string(test_name) + "-" + group;
      // Fresh seeds: never the seeds in the tests' files, nor those of the other protocol.
      v.seed = original.seed + (std::string(group) == "fresh" ? 100000u : 200000u);
      v.note = "fresh seeds (" + std::to_string(*v.seed) + ")";
      if (std::string(group) == "varied") {
        v.robot_speed_scale = sc::Range{0.8, 1.2};
        v.control_period = sc::Range{0.4, 0.6};
        v.note += ", the base's speed x0.8-1.2 and an action lasting 0.4-0.6 s, drawn per episode";
      }
      const fs::path file = dir / "variants" / (v.name + ".yaml");
      std::ofstream(file) << sc::scenario_variant_yaml(original.file, v);
      suite.push_back(sc::load_scenario(file.string()));
      labels.push_back({{}, group, test_name, {}});
    }
  }
  return labels;
}

std::vector<LabelledRun> read_generalization(const fs::path& dir) {
  std::vector<LabelledRun> worlds, tests;
  std::vector<fs::path> runs;
  for (const auto& e : fs::directory_iterator(dir))
    if (fs::exists(e.path() / "config.json") && fs::exists(e.path() / "episodes.csv")) runs.push_back(e.path());
  std::sort(runs.begin(), runs.end());
  for (const auto& r : runs) {
    LabelledRun l;
    l.summary = read_summary(r);
    const std::string name = r.filename().string();
    for (const char* group : {"fresh", "varied"}) {
      const std::string suffix = std::string("-") + group;
      if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
        l.group = group;
        l.base = name.substr(0, name.size() - suffix.size());
      }
    }
    if (l.group.empty()) {
      l.group = "worlds";
      l.tags = scenario::load_scenario_tags(read_config(r).scenario_file);
      worlds.push_back(l);
    } else {
      tests.push_back(l);
    }
  }
  auto rank = [](const LabelledRun& l) {
    const auto it = std::find(std::begin(kPaperTests), std::end(kPaperTests), l.base);
    return std::pair(l.group, static_cast<int>(it - std::begin(kPaperTests)));
  };
  std::stable_sort(tests.begin(), tests.end(), [&](const auto& a, const auto& b) { return rank(a) < rank(b); });
  worlds.insert(worlds.end(), tests.begin(), tests.end());
  if (worlds.empty()) throw std::runtime_error(dir.string() + ": no runs of a generalization suite in it");
  return worlds;
}

void write_generalization_report(const fs::path& dir, const std::vector<LabelledRun>& runs) {
  const std::string report = generalization_markdown(
      {runs}, "Run directory: " + dir.string() + "; one folder a run, the held-out worlds in worlds/, the test "
              "variants in variants/. Compare policies with: orchestrator report DIR DIR ...");
  std::ofstream(dir / "report.md") << report;
  std::vector<RunSummary> rows;
  for (const auto& r : runs) rows.push_back(r.summary);
  write_summary_array(dir, rows);
  std::printf("\n%s", report.c_str());
  try {
    write_worst_sheet(dir, runs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orchestrator: %s\n", e.what());  // the report stands without it
  }
}


void report_suite_folder(const fs::path& dir) {
  std::vector<fs::path> runs;
  for (const auto& e : fs::directory_iterator(dir))
    if (fs::exists(e.path() / "config.json") && fs::exists(e.path() / "episodes.csv")) runs.push_back(e.path());
  if (runs.empty()) throw std::runtime_error(dir.string() + ": neither a run directory (config.json) nor a folder of them");
  auto rank = [](const fs::path& d) {
    const auto it = std::find(std::begin(kPaperTests), std::end(kPaperTests), d.filename().string());
    return std::pair(static_cast<int>(it - std::begin(kPaperTests)), d.filename().string());
  };
  std::sort(runs.begin(), runs.end(), [&](const fs::path& x, const fs::path& y) { return rank(x) < rank(y); });
  std::vector<RunSummary> rows;
  for (const auto& r : runs) rows.push_back(summarise_dir(r));
  write_suite_report(dir, rows);
}

bool is_generalization_folder(const fs::path& dir) {
  return fs::is_directory(dir / "variants") || fs::is_directory(dir / "worlds");
}

int compare_replay(const fs::path& original, const fs::path& replayed) {
  const auto a = node::read_episode_log(original.string());
  const auto b = node::read_episode_log(replayed.string());
  int same = 0;
  std::string differ;
  for (const auto& [episode, r] : a) {
    const auto it = b.find(episode);
    if (it != b.end() && it->second.observation_hash == r.observation_hash && it->second.steps == r.steps &&
        it->second.actions == r.actions)
      ++same;
    else
      differ += (differ.empty() ? "" : ", ") + std::to_string(episode);
  }
  std::fprintf(stderr, "replay: %d of %zu episodes reproduced their observations and rewards bit for bit%s%s\n",
               same, a.size(), differ.empty() ? "" : "; differ: ", differ.c_str());
  return differ.empty() ? 0 : 3;
}

int report_dirs(const std::vector<std::string>& dirs, const std::string& compare_out) {
  const fs::path first(dirs.front());
  if (dirs.size() > 1 || is_generalization_folder(first)) {
    std::vector<std::vector<LabelledRun>> suites;
    for (const auto& d : dirs) {
      if (!is_generalization_folder(d))
        throw std::runtime_error(d + ": not a generalization suite's folder (no worlds/ or variants/); only those "
                                 "compare side by side");
      suites.push_back(read_generalization(d));
      if (suites.back().size() != suites.front().size())
        throw std::runtime_error(d + ": holds " + std::to_string(suites.back().size()) + " runs, " + dirs.front() + " " +
                                 std::to_string(suites.front().size()) + ": compare suites of the same episodes");
    }
    if (suites.size() == 1) {
      write_generalization_report(first, suites.front());
      return 0;
    }
    std::string names;
    for (const auto& d : dirs) names += (names.empty() ? "" : ", ") + d;
    const std::string md = generalization_markdown(suites, "Suites: " + names + ".");
    if (compare_out.empty()) std::printf("%s", md.c_str());
    else std::ofstream(compare_out) << md;
    return 0;
  }
  if (!fs::exists(first / "config.json")) {  // a suite: one run directory a test
    report_suite_folder(first);
    return 0;
  }
  summarise_dir(first);
  return 0;
}

}  // namespace follow::orchestrator
