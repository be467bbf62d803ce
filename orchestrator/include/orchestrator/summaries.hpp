#pragma once
// What a run directory, or a folder of them, says once the runs are done: summary.json,
// report.md and the plots of a run; the suite and generalization reports over several;
// the replay check. Reading a directory never changes it, except to write these files.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "follow_scenario/scenario.hpp"
#include "orchestrator/report.hpp"
#include "reward_monitor/metrics.hpp"

namespace follow::orchestrator {

/// The five tests of the paper, in its order.
inline constexpr const char* kPaperTests[] = {"test_base_square", "test_rotated_rectangle", "test_trapezoid",
                                              "test_eight", "test_irregular_room"};

/// Every episode line of a run's episodes.csv, each problem in it said on stderr.
std::vector<reward::EpisodeMetrics> read_episodes(const std::filesystem::path& dir);
/// An attempt the orchestrator gave up on can still have reached the CSV (the episode
/// ended as a node died): the latest attempt of each episode is the one that counts.
std::vector<reward::EpisodeMetrics> latest_attempts(const std::vector<reward::EpisodeMetrics>& all);

/// summary.json, report.md and the plots of a run directory from its CSV (printed too).
RunSummary summarise_run(const std::filesystem::path& dir, const std::string& scenario, const std::string& policy,
                         int retried);
/// The same for a run directory on disk, its scenario and policy from its config.json.
RunSummary summarise_dir(const std::filesystem::path& dir);
/// A finished run's summary read from its directory, which is left as it is.
RunSummary read_summary(const std::filesystem::path& dir);

/// The suite's report over a folder of runs, one a test: the paper's table beside its
/// failure rates, and plots/suite.png.
void write_suite_report(const std::filesystem::path& dir, const std::vector<RunSummary>& rows);
/// Rebuilds the suite report of a folder of run directories (the paper's tests first).
void report_suite_folder(const std::filesystem::path& dir);

/// The generalization suite's scenarios, written under `dir` and appended to `suite`:
/// the first `worlds` of the family's test split (worlds/), then the paper's five tests
/// with fresh seeds, then the same with the robot's speed scaled by 0.8-1.2 and an action
/// lasting 0.4-0.6 s, drawn per episode (variants/). Returns their labels in run order.
/// With split "validation": the first `worlds` of the validation split alone, the suite
/// that chooses between runs (the paper's tests are tests, and never chosen on).
std::vector<LabelledRun> generalization_scenarios(const std::string& family, int worlds,
                                                  const std::filesystem::path& dir,
                                                  std::vector<scenario::Scenario>& suite,
                                                  const std::string& split = "test");
/// A generalization suite's runs read back from its folder, with their labels.
std::vector<LabelledRun> read_generalization(const std::filesystem::path& dir);
/// report.md, summary.json (a row a run) and plots/worst_worlds.png of a suite.
void write_generalization_report(const std::filesystem::path& dir, const std::vector<LabelledRun>& runs);
/// A folder holds a generalization suite (worlds/ or variants/).
bool is_generalization_folder(const std::filesystem::path& dir);

/// `orchestrator report DIR...`: rebuilds the report of a run directory or of a suite's
/// folder of them, or of a generalization suite's folder; several generalization suites
/// side by side go to `compare_out` (stdout when empty). Returns the exit status.
int report_dirs(const std::vector<std::string>& dirs, const std::string& compare_out);

/// `orchestrator exits DIR`: every finished episode of a run directory, or of each run in a
/// folder of them, played again from its actions.jsonl on ground truth (track_episode,
/// the safe teacher keeping `teacher_clearance` with a lead of `teacher_lead` s), and DIR/exits.md and DIR/exits.csv
/// written from them (exits.hpp). A replay that does not end as episodes.csv says is left
/// out and named. 0 when every replay agreed, else 3.
int write_exits(const std::filesystem::path& dir, double teacher_clearance, double teacher_lead = 0.0);

/// Every episode of the original log against its replay: same steps, same hash. 0 when
/// all reproduced, else 3.
int compare_replay(const std::filesystem::path& original, const std::filesystem::path& replayed);

}  // namespace follow::orchestrator
