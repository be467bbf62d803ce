#include "orchestrator/report.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>

namespace follow::orchestrator {

Interval wilson_interval(int successes, int trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  const double n = trials, p = successes / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

namespace {

// Sums over episodes made means, and the failure rate with its interval.
RunSummary finished(RunSummary s) {
  if (s.episodes > 0) {
    s.failure_rate = static_cast<double>(s.failures) / s.episodes;
    s.mean_accumulated_reward /= s.episodes;
    s.mean_length /= s.episodes;
    s.mean_distance_error /= s.episodes;
    s.mean_in_view /= s.episodes;
  }
  s.failure_rate_95 = wilson_interval(s.failures, s.episodes);
  return s;
}

}  // namespace

RunSummary summarise(const std::string& scenario, const std::string& policy,
                     const std::vector<reward::EpisodeMetrics>& episodes, int retried) {
  RunSummary s;
  s.scenario = scenario;
  s.policy = policy;
  s.episodes = static_cast<int>(episodes.size());
  s.retried = retried;
  for (const auto& e : episodes) {
    s.failures += e.failed ? 1 : 0;
    if (e.failed) ++s.causes[reward::to_string(e.cause)];
    s.mean_accumulated_reward += e.accumulated_reward;
    s.mean_length += e.length;
    s.mean_distance_error += e.mean_distance_error;
    s.mean_in_view += e.in_view_fraction;
  }
  return finished(s);
}

std::optional<double> paper_failure_rate(const std::string& scenario) {
  static const std::map<std::string, double> paper = {{"test_base_square", 0.28}, {"test_rotated_rectangle", 0.38},
                                                      {"test_trapezoid", 0.46},   {"test_eight", 0.51},
                                                      {"test_irregular_room", 0.59}};
  const auto it = paper.find(scenario);
  if (it == paper.end()) return std::nullopt;
  return it->second;
}

namespace {

std::string causes_text(const RunSummary& s) {
  if (s.causes.empty()) return "none";
  std::string out;
  for (const auto& [cause, n] : s.causes) out += (out.empty() ? "" : ", ") + cause + " " + std::to_string(n);
  return out;
}

}  // namespace

std::string to_json(const RunSummary& s) {
  std::ostringstream o;
  o.precision(10);
  o << "{\"scenario\":\"" << s.scenario << "\",\"policy\":\"" << s.policy << "\",\"episodes\":" << s.episodes
    << ",\"failures\":" << s.failures << ",\"failure_rate\":" << s.failure_rate << ",\"failure_rate_95\":["
    << s.failure_rate_95.low << "," << s.failure_rate_95.high << "],\"mean_accumulated_reward\":"
    << s.mean_accumulated_reward << ",\"mean_episode_length\":" << s.mean_length
    << ",\"mean_distance_error\":" << s.mean_distance_error << ",\"mean_in_view_fraction\":" << s.mean_in_view
    << ",\"retried\":" << s.retried << ",\"failure_causes\":{";
  bool first = true;
  for (const auto& [cause, n] : s.causes) {
    o << (first ? "" : ",") << "\"" << cause << "\":" << n;
    first = false;
  }
  o << "}}";
  return o.str();
}

std::string to_markdown(const RunSummary& s, const std::string& config_note) {
  char line[512];
  std::ostringstream o;
  o << "# " << s.scenario << ", policy " << s.policy << "\n\n" << config_note << "\n\n";
  o << "| test | episodes | failure rate | 95% interval (Wilson) | mean accumulated reward | mean episode length |\n";
  o << "|---|---|---|---|---|---|\n";
  std::snprintf(line, sizeof line, "| %s | %d | %.2f | %.2f-%.2f | %.1f | %.1f |\n", s.scenario.c_str(), s.episodes,
                s.failure_rate, s.failure_rate_95.low, s.failure_rate_95.high, s.mean_accumulated_reward,
                s.mean_length);
  o << line << "\n";
  o << "Failure causes: " << causes_text(s);
  std::snprintf(line, sizeof line,
                ".\n\nMean distance error %.2f m; person in view %.0f%% of steps. Episodes retried (a node failed, "
                "or the episode stalled): %d.\n",
                s.mean_distance_error, 100.0 * s.mean_in_view, s.retried);
  o << line;
  return o.str();
}

std::string suite_markdown(const std::vector<RunSummary>& rows, const std::string& config_note) {
  char line[768];
  std::ostringstream o;
  o << "# " << (rows.empty() ? std::string("no tests") : "policy " + rows.front().policy) << ", " << rows.size()
    << " tests\n\n"
    << config_note << "\n\n";
  o << "| test | episodes | failure rate | 95% interval (Wilson) | paper | mean accumulated reward | mean episode "
       "length | failure causes |\n";
  o << "|---|---|---|---|---|---|---|---|\n";
  int episodes = 0, failures = 0, beaten = 0, compared = 0;
  for (const auto& s : rows) {
    const auto paper = paper_failure_rate(s.scenario);
    char ref[16] = "-";
    if (paper) std::snprintf(ref, sizeof ref, "%.2f", *paper);
    std::snprintf(line, sizeof line, "| %s | %d | %.2f | %.2f-%.2f | %s | %.1f | %.1f | %s |\n", s.scenario.c_str(),
                  s.episodes, s.failure_rate, s.failure_rate_95.low, s.failure_rate_95.high, ref,
                  s.mean_accumulated_reward, s.mean_length, causes_text(s).c_str());
    o << line;
    episodes += s.episodes;
    failures += s.failures;
    if (paper) {
      ++compared;
      beaten += s.failure_rate < *paper ? 1 : 0;
    }
  }
  const Interval all = wilson_interval(failures, episodes);
  std::snprintf(line, sizeof line, "\nAll tests: %d episodes, failure rate %.2f (%.2f-%.2f).", episodes,
                episodes > 0 ? static_cast<double>(failures) / episodes : 0.0, all.low, all.high);
  o << line;
  if (compared > 0) o << " Lower than the paper's on " << beaten << " of " << compared << " tests.";
  o << "\n";
  return o.str();
}

void count_turns(TurnReversals& t, const std::string& actions, bool person_lost) {
  auto reversed = [&](std::size_t i) {
    return (actions[i - 1] == '1' && actions[i] == '2') || (actions[i - 1] == '2' && actions[i] == '1');
  };
  t.steps += static_cast<int>(actions.size());
  for (std::size_t i = 1; i < actions.size(); ++i) t.reversals += reversed(i) ? 1 : 0;
  if (!person_lost) return;
  ++t.lost;
  // The pairs of neighbours among the last kAlternatingWindow actions.
  const std::size_t n = actions.size(), window = static_cast<std::size_t>(kAlternatingWindow);
  int last = 0;
  for (std::size_t i = n > window ? n - window + 1 : 1; i < n; ++i) last += reversed(i) ? 1 : 0;
  if (last >= kAlternatingReversals) ++t.lost_alternating;
}

RunSummary pooled(const std::vector<RunSummary>& runs, const std::string& name) {
  RunSummary s;
  s.scenario = name;
  s.policy = runs.empty() ? std::string() : runs.front().policy;
  for (const auto& r : runs) {
    s.episodes += r.episodes;
    s.failures += r.failures;
    s.retried += r.retried;
    for (const auto& [cause, n] : r.causes) s.causes[cause] += n;
    s.mean_accumulated_reward += r.mean_accumulated_reward * r.episodes;
    s.mean_length += r.mean_length * r.episodes;
    s.mean_distance_error += r.mean_distance_error * r.episodes;
    s.mean_in_view += r.mean_in_view * r.episodes;
    s.turns.steps += r.turns.steps;
    s.turns.reversals += r.turns.reversals;
    s.turns.lost += r.turns.lost;
    s.turns.lost_alternating += r.turns.lost_alternating;
  }
  return finished(s);
}

std::vector<const LabelledRun*> worst_worlds(const std::vector<LabelledRun>& suite, std::size_t count) {
  std::vector<const LabelledRun*> w;
  for (const auto& r : suite)
    if (r.group == "worlds" && r.summary.failures > 0) w.push_back(&r);
  std::stable_sort(w.begin(), w.end(), [](const LabelledRun* a, const LabelledRun* b) {
    return a->summary.failures != b->summary.failures ? a->summary.failures > b->summary.failures
                                                      : a->summary.scenario < b->summary.scenario;
  });
  if (w.size() > count) w.resize(count);
  return w;
}

namespace {

std::string cell(const RunSummary& s) {
  if (s.episodes == 0) return "-";
  char b[96];
  std::snprintf(b, sizeof b, "%.2f (%.2f-%.2f)", s.failure_rate, s.failure_rate_95.low, s.failure_rate_95.high);
  return b;
}

std::string tag_of(const LabelledRun& r, const std::string& key) {
  for (const auto& [k, v] : r.tags)
    if (k == key) return v;
  return "?";
}

// One table: a row per label, a column per suite, the pooled failure rate of the runs
// each row selects.
void table(std::ostringstream& o, const std::vector<std::vector<LabelledRun>>& suites, const std::string& head,
           const std::vector<std::string>& rows,
           const std::function<bool(const LabelledRun&, const std::string&)>& selects, bool with_paper) {
  o << "| " << head << " | episodes |" << (with_paper ? " paper |" : "");
  for (const auto& s : suites) o << " " << (s.empty() ? std::string("?") : s.front().summary.policy) << " |";
  o << "\n|---|---|" << (with_paper ? "---|" : "");
  for (std::size_t i = 0; i < suites.size(); ++i) o << "---|";
  o << "\n";
  for (const auto& row : rows) {
    std::vector<RunSummary> cells;
    for (const auto& suite : suites) {
      std::vector<RunSummary> picked;
      for (const auto& r : suite)
        if (selects(r, row)) picked.push_back(r.summary);
      cells.push_back(pooled(picked, row));
    }
    o << "| " << row << " | " << (cells.empty() ? 0 : cells.front().episodes) << " |";
    if (with_paper) {
      const auto p = paper_failure_rate(row);
      char b[16] = "-";
      if (p) std::snprintf(b, sizeof b, "%.2f", *p);
      o << " " << b << " |";
    }
    for (const auto& c : cells) o << " " << cell(c) << " |";
    o << "\n";
  }
  o << "\n";
}

}  // namespace

std::string generalization_markdown(const std::vector<std::vector<LabelledRun>>& suites, const std::string& note) {
  std::ostringstream o;
  o << "# Generalization: ";
  for (std::size_t i = 0; i < suites.size(); ++i)
    o << (i ? ", " : "") << (suites[i].empty() ? std::string("?") : suites[i].front().summary.policy);
  o << "\n\n" << note << "\n\nEvery cell: failure rate (95% Wilson interval) over the same episodes for every "
                            "column.\n\n";
  if (suites.empty()) return o.str();
  const auto& first = suites.front();
  int worlds = 0;
  std::string family, split;
  for (const auto& r : first)
    if (r.group == "worlds") ++worlds, family = tag_of(r, "family"), split = tag_of(r, "split");
  if (worlds > 0) {
    const std::string kind = split == "validation" ? "validation" : "held-out";
    o << "## " << (split == "validation" ? "Validation" : "Held-out") << " worlds: " << worlds << " worlds of " << family
      << " " << split << " split\n\n";
    table(o, suites, "worlds", {"all " + kind + " worlds"}, [](const LabelledRun& r, const std::string&) { return r.group == "worlds"; },
          false);
    // Each policy's worlds pooled: their reward, and how the policy turned where its runs
    // kept action logs.
    std::vector<RunSummary> world_pools;
    for (const auto& s : suites) {
      std::vector<RunSummary> w;
      for (const auto& r : s)
        if (r.group == "worlds") w.push_back(r.summary);
      world_pools.push_back(pooled(w, "worlds"));
    }
    o << "Mean accumulated reward (Eq. 1) over them:";
    for (const RunSummary& p : world_pools) {
      char b[96];
      std::snprintf(b, sizeof b, " %s %.1f (length %.1f);", p.policy.c_str(), p.mean_accumulated_reward, p.mean_length);
      o << b;
    }
    o << "\n\n";
    std::ostringstream turns;
    for (const RunSummary& p : world_pools) {
      if (p.turns.steps == 0) continue;
      char b[192];
      std::snprintf(b, sizeof b, " %s %.2f of steps, lost %d of %d times alternating;", p.policy.c_str(),
                    static_cast<double>(p.turns.reversals) / p.turns.steps, p.turns.lost_alternating, p.turns.lost);
      turns << b;
    }
    if (!turns.str().empty())
      o << "Turns reversed (left after right or right after left), and the episodes that lost the person with the "
           "policy alternating (at least "
        << kAlternatingReversals << " reversals in its last " << kAlternatingWindow << " actions):" << turns.str()
        << "\n\n";
    for (const char* key : {"room", "path", "turns", "timing", "obstacles", "light", "walls", "person_height", "room_size"}) {
      std::vector<std::string> values;
      std::set<std::string> seen;
      for (const auto& r : first)
        if (r.group == "worlds" && seen.insert(tag_of(r, key)).second) values.push_back(tag_of(r, key));
      std::sort(values.begin(), values.end());
      o << "### By " << key << "\n\n";
      const std::string k = key;
      table(o, suites, key, values,
            [k](const LabelledRun& r, const std::string& v) { return r.group == "worlds" && tag_of(r, k) == v; }, false);
    }
    o << "### The worlds that failed most\n\n| policy | world (failures of its episodes: causes) |\n|---|---|\n";
    for (const auto& s : suites) {
      o << "| " << (s.empty() ? std::string("?") : s.front().summary.policy) << " | ";
      bool any = false;
      for (const LabelledRun* r : worst_worlds(s, 6)) {
        o << (any ? "; " : "") << r->summary.scenario << " (" << tag_of(*r, "room") << ", " << tag_of(*r, "path") << ") "
          << r->summary.failures << "/" << r->summary.episodes << ": " << causes_text(r->summary);
        any = true;
      }
      o << (any ? "" : "none failed") << " |\n";
    }
    o << "\n";
  }
  for (const auto& [group, title] : {std::pair<std::string, std::string>{"fresh", "The paper's five tests, fresh seeds"},
                                     {"varied", "The paper's five tests, fresh seeds, robot speed and action duration varied"}}) {
    std::vector<std::string> tests;
    for (const auto& r : first)
      if (r.group == group) tests.push_back(r.base);
    if (tests.empty()) continue;
    o << "## " << title << "\n\n";
    tests.push_back("all five");
    const std::string g = group;
    table(o, suites, "test", tests,
          [g](const LabelledRun& r, const std::string& t) { return r.group == g && (t == "all five" || r.base == t); }, true);
  }
  return o.str();
}

}  // namespace follow::orchestrator
