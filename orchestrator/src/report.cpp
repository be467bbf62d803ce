#include "orchestrator/report.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace follow::orchestrator {

Interval wilson_interval(int successes, int trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  const double n = trials, p = successes / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

int count_retries(const std::string& run_log) {
  std::ifstream in(run_log);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line.find("\"event\":\"retry\"") != std::string::npos;
  return n;
}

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

}  // namespace follow::orchestrator
