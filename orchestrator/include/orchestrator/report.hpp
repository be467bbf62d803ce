#pragma once
// What a run reports: the paper's Table 5/6 figures from the episodes it finished.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "reward_monitor/metrics.hpp"

namespace follow::orchestrator {

/// Wilson score interval of a binomial proportion: {low, high}.
struct Interval {
  double low = 0.0;
  double high = 0.0;
};
Interval wilson_interval(int successes, int trials, double z = 1.959964);

/// How the policy turned, from its actions (actions.jsonl): the steps whose turn reverses
/// the one before (left after right, right after left), and the episodes where the person
/// was lost with the policy alternating (at least kAlternatingReversals of the turns
/// among its last kAlternatingWindow actions reversing the one before): a policy that has
/// not kept which side the person left by.
struct TurnReversals {
  int steps = 0;
  int reversals = 0;
  int lost = 0;              ///< episodes that ended with the person lost (and an action log)
  int lost_alternating = 0;  ///< ...of them, those that ended alternating
};
inline constexpr int kAlternatingWindow = 8;
inline constexpr int kAlternatingReversals = 5;
/// Adds one episode's actions (a digit an action: 0 forward, 1 left, 2 right).
void count_turns(TurnReversals& t, const std::string& actions, bool person_lost);

struct RunSummary {
  std::string scenario;
  std::string policy;
  int episodes = 0;
  int failures = 0;
  double failure_rate = 0.0;
  Interval failure_rate_95;
  double mean_accumulated_reward = 0.0;
  double mean_length = 0.0;
  double mean_distance_error = 0.0;
  double mean_in_view = 0.0;
  std::map<std::string, int> causes;  ///< failure causes and their counts
  int retried = 0;                    ///< episodes run again after a node failed
  TurnReversals turns;                ///< empty where the run kept no action log
};

RunSummary summarise(const std::string& scenario, const std::string& policy,
                     const std::vector<reward::EpisodeMetrics>& episodes, int retried);

/// The failure rate the paper reports for one of its five tests (Table 5/6), by our
/// scenario name; nothing for any other scenario.
std::optional<double> paper_failure_rate(const std::string& scenario);


std::string to_json(const RunSummary& s);
/// A Markdown report in the layout of the paper's Tables 5 and 6.
std::string to_markdown(const RunSummary& s, const std::string& config_note);
/// The same over several tests, one row each, beside the paper's failure rate where it
/// has one, with the failure causes per test.
std::string suite_markdown(const std::vector<RunSummary>& rows, const std::string& config_note);

/// One run of a generalization suite with its scenario's labels. `group` is "worlds"
/// (a held-out procedural world), "fresh" (a paper test under fresh seeds) or "varied"
/// (the same with the robot-speed and action-duration variations).
struct LabelledRun {
  RunSummary summary;
  std::string group;
  std::string base;  ///< the paper test a fresh or varied run comes from
  std::vector<std::pair<std::string, std::string>> tags;
};

/// The runs' episodes pooled into one summary named `name` (means weighted by episodes).
RunSummary pooled(const std::vector<RunSummary>& runs, const std::string& name);

/// The generalization report over one or more policies' suites on the same episodes (one
/// column each): the held-out worlds pooled and broken down by every label, the worlds
/// that failed most, then the paper's five tests with fresh seeds and with the variations.
std::string generalization_markdown(const std::vector<std::vector<LabelledRun>>& suites, const std::string& note);

/// The worlds of a suite, most failures first (ties by name), at most `count`.
std::vector<const LabelledRun*> worst_worlds(const std::vector<LabelledRun>& suite, std::size_t count);

}  // namespace follow::orchestrator
