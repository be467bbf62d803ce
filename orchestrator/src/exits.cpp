#include "orchestrator/exits.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace follow::orchestrator {
namespace {

// The turn toward a person at `bearing` (left positive): 1 left, 2 right.
int toward_turn(double bearing) { return bearing > 0.0 ? 1 : 2; }

bool is_turn(int a) { return a == 1 || a == 2; }

// Counts `action` as forward, toward or away from a person at `bearing`.
void classify(int action, double bearing, int& forward, int& toward, int& away) {
  if (action == 0) ++forward;
  else if (action == toward_turn(bearing)) ++toward;
  else ++away;
}

std::string share(int k, int n) {
  if (n == 0) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", static_cast<double>(k) / n);
  return b;
}

}  // namespace

int exit_bucket(int since) { return since <= 0 ? 0 : since <= 2 ? 1 : since <= 5 ? 2 : 3; }

void add_exits(ExitSummary& s, const TrackedEpisode& e) {
  ++s.episodes;
  const bool person_lost = e.status == episode::Status::kFailure && e.cause == episode::Cause::kPersonLost;
  if (person_lost) ++s.lost_episodes;
  const int last = e.length();
  for (int k = 1; k <= last; ++k) {
    const TrackStep& before = e.steps[static_cast<std::size_t>(k - 1)];
    if (!before.in_view || e.steps[static_cast<std::size_t>(k)].in_view) continue;
    int m = k;  // the last state of the run out of view
    while (m < last && !e.steps[static_cast<std::size_t>(m + 1)].in_view) ++m;
    const bool found = m < last;
    ExitGroup& g = found ? s.found : person_lost ? s.lost : s.ended;
    const TrackStep& out = e.steps[static_cast<std::size_t>(k)];
    ++g.exits;
    if (std::abs(out.bearing) > e.half_fov) ++g.at_edge;
    classify(before.action, before.bearing, g.before_forward, g.before_toward, g.before_away);
    if (before.action == before.teacher) ++g.before_teacher;
    if (out.action >= 0) classify(out.action, out.bearing, g.first_forward, g.first_toward, g.first_away);
    // The actions taken out of view: from states k .. m (the last state has none).
    for (int j = k; j <= m && j < last; ++j) {
      const TrackStep& st = e.steps[static_cast<std::size_t>(j)];
      const int b = exit_bucket(j - k);
      ++g.steps[static_cast<std::size_t>(b)];
      if (st.action == st.teacher) ++g.agreed[static_cast<std::size_t>(b)];
      if (is_turn(st.action) && st.action == toward_turn(st.bearing)) ++g.toward;
      if (j > k) {
        const int prev = e.steps[static_cast<std::size_t>(j - 1)].action;
        if (is_turn(prev) && is_turn(st.action)) {
          ++g.turn_pairs;
          if (prev != st.action) ++g.reversals;
        }
      }
    }
    k = m;
  }
}

ExitSummary summarise_exits(const std::vector<TrackedEpisode>& episodes) {
  ExitSummary s;
  for (const auto& e : episodes) add_exits(s, e);
  return s;
}

std::string exits_markdown(const ExitSummary& s) {
  std::ostringstream o;
  o << s.episodes << " episodes, " << s.lost_episodes << " of them ended with the person lost.\n\n";
  o << "| exits, by how they ended | exits | at the view's edge | the action that let the person out: forward / "
       "toward / away | ... the teacher's | first action out of view: forward / toward / away | the teacher's "
       "action out of view, steps since the exit: 0 / 1-2 / 3-5 / 6+ | out-of-view steps turning toward the person "
       "| turns reversing the one before |\n";
  o << "|---|---|---|---|---|---|---|---|---|\n";
  auto row = [&](const char* name, const ExitGroup& g) {
    const int n = g.exits, first = g.first_forward + g.first_toward + g.first_away;
    o << "| " << name << " | " << n << " | " << share(g.at_edge, n) << " | " << share(g.before_forward, n) << " / "
      << share(g.before_toward, n) << " / " << share(g.before_away, n) << " | " << share(g.before_teacher, n) << " | "
      << share(g.first_forward, first) << " / " << share(g.first_toward, first) << " / " << share(g.first_away, first)
      << " | ";
    for (std::size_t b = 0; b < g.steps.size(); ++b)
      o << (b ? " / " : "") << share(g.agreed[b], g.steps[b]) << " (" << g.steps[b] << ")";
    o << " | " << share(g.toward, g.run_steps()) << " | " << share(g.reversals, g.turn_pairs) << " |\n";
  };
  row("found again", s.found);
  row("lost (the episode failed)", s.lost);
  row("the episode ended otherwise", s.ended);
  o << "\nAn exit is a state with the person out of view (outside the camera's field of view, or farther than the "
       "lost distance) after one in view. Toward: the turn to the side the person is on at that state. The teacher "
       "is the safe teacher on the same world, asked at every state (it never drove). Shares of the exits, or of "
       "the steps counted in brackets; the replay's states are in exits.csv.\n";
  return o.str();
}

std::string exits_csv(const std::vector<TrackedEpisode>& episodes) {
  std::ostringstream o;
  o << "world,episode,step,in_view,distance,bearing,action,teacher,robot_x,robot_y,robot_yaw,person_x,person_y\n";
  char b[256];
  for (const auto& e : episodes)
    for (std::size_t k = 0; k < e.steps.size(); ++k) {
      const TrackStep& s = e.steps[k];
      std::snprintf(b, sizeof b, ",%u,%zu,%d,%.3f,%.4f,%d,%d,%.3f,%.3f,%.4f,%.3f,%.3f\n", e.episode, k, s.in_view ? 1 : 0,
                    s.distance, s.bearing, s.action, s.teacher, s.robot_x, s.robot_y, s.robot_yaw, s.person_x, s.person_y);
      o << e.world << b;
    }
  return o.str();
}

}  // namespace follow::orchestrator
