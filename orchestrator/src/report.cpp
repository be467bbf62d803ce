#include "orchestrator/report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace follow::orchestrator {

Interval wilson_interval(int successes, int trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  const double n = trials, p = successes / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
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
  o << "Failure causes: ";
  if (s.causes.empty()) o << "none";
  bool first = true;
  for (const auto& [cause, n] : s.causes) {
    o << (first ? "" : ", ") << cause << " " << n;
    first = false;
  }
  std::snprintf(line, sizeof line,
                ".\n\nMean distance error %.2f m; person in view %.0f%% of steps. Episodes retried after a node "
                "failure: %d.\n",
                s.mean_distance_error, 100.0 * s.mean_in_view, s.retried);
  o << line;
  return o.str();
}

}  // namespace follow::orchestrator
