// `orchestrator exits DIR`: a run's episodes (or every run's of a suite) played again
// from actions.jsonl on ground truth, each replay checked against episodes.csv, and the
// exits of the person from the view summarised (exits.hpp).
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "follow_episode/episode_log.hpp"
#include "orchestrator/exits.hpp"
#include "orchestrator/procedural.hpp"
#include "orchestrator/run_dir.hpp"
#include "orchestrator/summaries.hpp"

namespace follow::orchestrator {
namespace fs = std::filesystem;
namespace {

// The scenario a run played: its file as recorded, else the file of that name in its
// suite's worlds/ or variants/ (a suite moved since), else the scenario by name.
scenario::Scenario run_scenario(const fs::path& run, const RunConfig& c) {
  if (c.mix.size() > 1 || !c.pool.empty())
    throw std::runtime_error(run.string() + ": plays several scenarios (a mix or a pool); exits reads runs of one");
  std::vector<fs::path> candidates;
  if (!c.scenario_file.empty()) {
    const fs::path f(c.scenario_file);
    candidates = {f, run.parent_path() / "worlds" / f.filename(), run.parent_path() / "variants" / f.filename()};
  }
  for (const auto& f : candidates)
    if (fs::exists(f)) return scenario::load_scenario(f.string());
  return scenario::load_scenario(scenario::resolve_scenario(c.scenario));
}

}  // namespace

int write_exits(const fs::path& dir, double teacher_clearance, double teacher_lead) {
  std::vector<fs::path> runs;
  if (fs::exists(dir / "config.json")) {
    runs.push_back(dir);
  } else {
    for (const auto& e : fs::directory_iterator(dir))
      if (fs::exists(e.path() / "config.json")) runs.push_back(e.path());
    std::sort(runs.begin(), runs.end());
  }
  if (runs.empty()) throw std::runtime_error(dir.string() + ": neither a run directory (config.json) nor a folder of them");
  const sim::RobotModel robot = sim::load_robot_model(FOLLOW_DEFAULT_URDF);
  std::vector<TrackedEpisode> tracked;
  std::vector<std::string> diverged;
  std::string policy;
  int episodes = 0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const fs::path& run = runs[r];
    const RunConfig c = read_config(run);
    if (policy.empty()) policy = c.policy;
    const fs::path log = run / "actions.jsonl";
    if (!fs::exists(log)) throw std::runtime_error(log.string() + ": missing; exits plays the logged actions again");
    const scenario::Scenario s = run_scenario(run, c);
    const auto records = episode::read_episode_log(log.string());
    std::map<std::uint32_t, reward::EpisodeMetrics> ended;
    for (const auto& m : latest_attempts(read_episodes(run))) ended[m.id.episode] = m;
    for (const auto& [index, record] : records) {
      const auto it = ended.find(index);
      if (it == ended.end()) continue;  // never finished: nothing to check the replay against
      ++episodes;
      TrackedEpisode t = track_episode(s, robot, record.seed, index, record.actions, teacher_clearance, teacher_lead);
      const bool failed = t.status == episode::Status::kFailure;
      if (t.length() != it->second.length || failed != it->second.failed || (failed && t.cause != it->second.cause)) {
        diverged.push_back(run.filename().string() + " episode " + std::to_string(index) + " (logged " +
                           std::to_string(it->second.length) + " steps, " + episode::to_string(it->second.cause) +
                           "; replayed " + std::to_string(t.length()) + ", " + episode::to_string(t.cause) + ")");
        continue;
      }
      tracked.push_back(std::move(t));
    }
    std::fprintf(stderr, "\rexits: %zu of %zu runs played again", r + 1, runs.size());
  }
  std::fprintf(stderr, "\n");
  std::ostringstream md;
  md << "# Where the person left the view: " << dir.filename().string() << "\n\nPolicy " << policy << "; "
     << runs.size() << " run(s), " << episodes << " finished episodes played again from their actions.jsonl on ground "
     << "truth, the safe teacher (clearance " << teacher_clearance << " m, lead " << teacher_lead
     << " s) asked at every state.";
  if (!diverged.empty()) {
    md << " " << diverged.size() << " replay(s) did not end as episodes.csv says and are left out:";
    for (const auto& d : diverged) md << "\n- " << d;
    md << "\n";
  }
  md << "\n\n" << exits_markdown(summarise_exits(tracked));
  std::ofstream(dir / "exits.md") << md.str();
  std::ofstream csv(dir / "exits.csv");
  csv << exits_csv(tracked);
  if (!csv.flush()) throw std::runtime_error((dir / "exits.csv").string() + ": cannot write");
  std::printf("%s", md.str().c_str());
  return diverged.empty() ? 0 : 3;
}

}  // namespace follow::orchestrator
