#include "actor_driver/script_player.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "follow_episode/random.hpp"

namespace follow::actor {

ScriptPlayer::ScriptPlayer(scenario::ActorScript script, double stride_length)
    : script_(std::move(script)), stride_(stride_length) {
  if (!(stride_ > 0.0)) throw std::invalid_argument("stride length must be > 0 m");
  double offset = 0.0;
  for (const auto& traj : script_.trajectories) {
    const auto& w = traj.waypoints;
    if (w.size() < 2) throw std::invalid_argument("a trajectory needs at least two waypoints");
    const std::size_t n = w.size();
    const auto pos = [&](std::size_t i) -> Eigen::Vector3d { return w[i].X_WA.translation(); };
    // A closed path (last waypoint on the first) takes its end tangents across the seam.
    const bool closed = script_.loop && (pos(0) - pos(n - 1)).norm() < 1e-6 && n > 2;
    const double k = 1.0 - traj.tension;
    std::vector<Eigen::Vector3d> tangent(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0 && i + 1 < n) tangent[i] = 0.5 * k * (pos(i + 1) - pos(i - 1));
      else if (closed) tangent[i] = 0.5 * k * (pos(1) - pos(n - 2));
      else if (i == 0) tangent[i] = k * (pos(1) - pos(0));
      else tangent[i] = k * (pos(n - 1) - pos(n - 2));
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
      Segment s;
      s.t0 = offset + w[i].time;
      s.t1 = offset + w[i + 1].time;
      s.p0 = pos(i);
      s.p1 = pos(i + 1);
      s.m0 = tangent[i];
      s.m1 = tangent[i + 1];
      s.q0 = Eigen::Quaterniond(w[i].X_WA.linear());
      s.q1 = Eigen::Quaterniond(w[i + 1].X_WA.linear());
      s.arc.assign(kArcSamples + 1, 0.0);
      Eigen::Vector3d prev = s.p0;
      for (int j = 1; j <= kArcSamples; ++j) {
        const Eigen::Vector3d p = position(s, static_cast<double>(j) / kArcSamples);
        s.arc[j] = s.arc[j - 1] + (p - prev).head<2>().norm();
        prev = p;
      }
      s.s0 = length_;
      length_ += s.arc.back();
      segments_.push_back(std::move(s));
    }
    offset += traj.duration();
  }
  if (segments_.empty()) throw std::invalid_argument("the actor script has no trajectory");
  duration_ = offset;
  if (!(duration_ > 0.0)) throw std::invalid_argument("the actor script lasts no time");
}

Eigen::Vector3d ScriptPlayer::position(const Segment& s, double u) const {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * s.p0 + (u3 - 2 * u2 + u) * s.m0 + (-2 * u3 + 3 * u2) * s.p1 + (u3 - u2) * s.m1;
}

const ScriptPlayer::Segment& ScriptPlayer::segment_at(double t) const {
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double x, const Segment& s) { return x < s.t1; });
  if (it == segments_.end()) return segments_.back();
  return *it;
}

double ScriptPlayer::distance_in_pass(double t) const {
  const Segment& s = segment_at(t);
  // Before a trajectory's first waypoint time (a script that does not start at 0) the
  // person stands at its first waypoint.
  const double span = s.t1 - s.t0;
  const double u = span > 0 ? std::clamp((t - s.t0) / span, 0.0, 1.0) : 1.0;
  const double x = u * kArcSamples;
  const int j = std::min(static_cast<int>(x), kArcSamples - 1);
  return s.s0 + s.arc[j] + (x - j) * (s.arc[j + 1] - s.arc[j]);
}

PersonState ScriptPlayer::at(double script_time) const {
  PersonState st;
  st.script_time = script_time;
  double t = std::max(0.0, script_time);
  double passes = 0.0;
  if (script_.loop) {
    passes = std::floor(t / duration_);
    t -= passes * duration_;
  } else {
    t = std::min(t, duration_);
  }
  const Segment& s = segment_at(t);
  const double span = s.t1 - s.t0;
  const double u = span > 0 ? std::clamp((t - s.t0) / span, 0.0, 1.0) : 1.0;
  Eigen::Vector3d p = position(s, u);
  st.X_WH.translation() = Eigen::Vector3d(p.x(), p.y(), 0.0);
  // Only the heading matters for a walking person on the floor.
  const Eigen::Vector3d fwd = s.q0.slerp(u, s.q1) * Eigen::Vector3d::UnitX();
  st.X_WH.linear() = Eigen::AngleAxisd(std::atan2(fwd.y(), fwd.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  st.distance = passes * length_ + distance_in_pass(t);
  st.walk_phase = std::fmod(st.distance / stride_, 1.0);
  const bool ended = !script_.loop && script_time >= duration_;
  st.walking = script_time >= 0.0 && !ended;
  if (st.walking) {
    const double h = 1e-3;
    const double a = std::max(0.0, t - h), b = std::min(duration_, t + h);
    st.speed = b > a ? (distance_in_pass(b) - distance_in_pass(a)) / (b - a) : 0.0;
  }
  return st;
}

EpisodeVariation draw_variation(const scenario::Randomization& r, std::uint64_t seed, std::uint32_t episode,
                                std::size_t scripts) {
  auto rng = episode::component_rng(seed, episode, "actor_driver");
  EpisodeVariation v;
  v.speed_scale = episode::uniform(rng, r.person_speed_scale.lo, r.person_speed_scale.hi);
  v.start_phase = episode::uniform(rng, r.start_phase.lo, r.start_phase.hi);
  if (scripts > 1)  // drawn last: a scenario of one script sees the same draws as before
    v.script = std::min(scripts - 1, static_cast<std::size_t>(episode::uniform(rng, 0.0, static_cast<double>(scripts))));
  return v;
}

std::vector<ScriptPlayer> script_players(const scenario::Scenario& s) {
  std::vector<ScriptPlayer> players;
  players.reserve(s.scripts.size());
  for (const auto& script : s.scripts) players.emplace_back(script, s.stride_length);
  if (players.empty()) players.emplace_back(s.script, s.stride_length);
  return players;
}

void ActorEpisode::reset(double t_reset, const EpisodeVariation& variation) {
  variation_ = variation;
  tau0_ = variation.start_phase * player_->duration();
  t_start_ = t_reset;
  started_ = player_->script().auto_start;
}

void ActorEpisode::start(double t) {
  if (started_) return;
  started_ = true;
  t_start_ = t;
}

PersonState ActorEpisode::state_at(double t) const {
  const double elapsed = started_ ? t - t_start_ - player_->script().delay_start : -1.0;
  if (elapsed < 0.0) {  // waiting for the start command or the delay
    PersonState st = player_->at(tau0_);
    st.walking = false;
    st.speed = 0.0;
    return st;
  }
  PersonState st = player_->at(tau0_ + elapsed * variation_.speed_scale);
  st.speed *= variation_.speed_scale;
  return st;
}

Eigen::Isometry3d robot_start(const ScriptPlayer& player, const ActorEpisode& episode,
                              const scenario::RobotStart& start, double t_reset) {
  const PersonState person = episode.state_at(t_reset);
  // Walk the script back until `behind` metres of path lie between robot and person.
  const double tau0 = episode.start_script_time();
  const double target = person.distance - start.behind;
  double lo = tau0 - player.duration(), hi = tau0;
  auto distance = [&](double tau) {  // unwrapped distance, also before script time 0
    const double d = player.duration();
    const double k = std::floor(tau / d);
    return player.at(tau - k * d).distance + k * player.length();
  };
  if (!player.script().loop) lo = 0.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (distance(mid) < target ? lo : hi) = mid;
  }
  const double d = player.duration();
  const double tau_b = hi - std::floor(hi / d) * d;
  return scenario::robot_start_pose(player.at(player.script().loop ? tau_b : std::max(0.0, hi)).X_WH,
                                    person.X_WH, start);
}

}  // namespace follow::actor
