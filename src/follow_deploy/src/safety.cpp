#include "follow_deploy/safety.hpp"

#include <algorithm>
#include <cmath>

namespace follow::deploy {

const char* to_string(SafetyState s) {
  switch (s) {
    case SafetyState::kWaiting: return "waiting";
    case SafetyState::kFollowing: return "following";
    case SafetyState::kSearching: return "searching";
    case SafetyState::kStopped: return "stopped";
  }
  return "unknown";
}

std::string check_options(const SafetyOptions& o) {
  const auto& l = o.limits;
  for (double v : {l.max_linear, l.max_reverse, l.max_angular, l.max_linear_accel, l.max_angular_accel,
                   o.control_period, o.frame_timeout, o.search_angle, o.search_speed, o.max_accel_interval,
                   o.max_frame_age})
    if (!std::isfinite(v) || v < 0) return "every limit, period and timeout must be a finite number >= 0";
  if (l.max_linear <= 0 || l.max_angular <= 0) return "the speed limits must be above 0";
  if (l.max_linear_accel <= 0 || l.max_angular_accel <= 0) return "the acceleration limits must be above 0";
  if (o.control_period <= 0) return "the control period must be above 0";
  if (o.frame_timeout <= 0) return "the frame timeout must be above 0";
  if (o.max_accel_interval <= 0) return "the acceleration interval must be above 0";
  if (o.resume_frames < 1) return "at least one fresh frame must come before moving again";
  if (o.lost_steps < 0) return "the person-lost steps must be >= 0 (0: never search)";
  if (o.search_speed > l.max_angular) return "the search speed exceeds the angular speed limit";
  return "";
}

SafetyLayer::SafetyLayer(const SafetyOptions& options) : options_(options) {}

bool SafetyLayer::frame(double now, std::int64_t stamp_ns, double age) {
  if (options_.max_frame_age > 0 && std::isfinite(age) && age > options_.max_frame_age) {
    ++stale_stamps_;  // delivered late (a backed-up network, a replayed buffer)
    return false;
  }
  if (have_frame_ && stamp_ns <= last_stamp_) {
    ++stale_stamps_;  // the same frame again, or an older one: not a sign of a live camera
    return false;
  }
  have_frame_ = true;
  last_fresh_ = now;
  last_stamp_ = stamp_ns;
  if (stale_) ++fresh_since_stale_;
  return true;
}

void SafetyLayer::estop(bool on) { estop_ = on; }

void SafetyLayer::policy(double now, Twist2 target) {
  if (!std::isfinite(target.linear) || !std::isfinite(target.angular)) {
    ++non_finite_;
    target = {};
  }
  const auto& l = options_.limits;
  target_ = {std::clamp(target.linear, -l.max_reverse, l.max_linear),
             std::clamp(target.angular, -l.max_angular, l.max_angular)};
  ramp_from_ = out_;
  target_time_ = now;
  have_target_ = true;
  if (stale_ && fresh_since_stale_ >= options_.resume_frames) stepped_since_stale_ = true;
}

void SafetyLayer::person(bool seen, double bearing) {
  if (seen) {
    unseen_ = 0;
    last_bearing_ = std::isfinite(bearing) ? bearing : 0.0;
    searched_ = 0.0;
  } else {
    ++unseen_;
  }
}

void SafetyLayer::reset() {
  unseen_ = 0;
  searched_ = 0.0;
  have_target_ = false;
  have_frame_ = false;  // the next frame is fresh whatever its stamp (a restarted camera)
  stale_ = false;
  fresh_since_stale_ = 0;
  stepped_since_stale_ = false;
}

void SafetyLayer::shutdown() { shutdown_ = true; }

bool SafetyLayer::take_change() {
  const bool c = changed_;
  changed_ = false;
  return c;
}

void SafetyLayer::set(SafetyState s, const std::string& why) {
  if (s != state_ || why != reason_) changed_ = true;
  state_ = s;
  reason_ = why;
}

Twist2 SafetyLayer::limited(Twist2 want, double dt) const {
  const auto& l = options_.limits;
  want.linear = std::clamp(want.linear, -l.max_reverse, l.max_linear);
  want.angular = std::clamp(want.angular, -l.max_angular, l.max_angular);
  const double dv = l.max_linear_accel * dt, dw = l.max_angular_accel * dt;
  Twist2 o{out_.linear + std::clamp(want.linear - out_.linear, -dv, dv),
           out_.angular + std::clamp(want.angular - out_.angular, -dw, dw)};
  o.linear = std::clamp(o.linear, -l.max_reverse, l.max_linear);
  o.angular = std::clamp(o.angular, -l.max_angular, l.max_angular);
  return o;
}

Twist2 SafetyLayer::command(double now) {
  if (!have_out_) {
    have_out_ = true;
    out_time_ = now;
  }
  const double elapsed = std::max(0.0, now - out_time_);
  if (state_ == SafetyState::kSearching) searched_ += std::abs(out_.angular) * elapsed;  // turned since the last command
  const double dt = std::min(elapsed, options_.max_accel_interval);
  auto emergency = [&](SafetyState s, const char* why) {
    set(s, why);
    out_ = {};
    out_time_ = now;
    return out_;
  };
  if (shutdown_) return emergency(SafetyState::kStopped, "shutdown");
  if (estop_) return emergency(SafetyState::kStopped, "e-stop");
  if (!have_frame_) return emergency(SafetyState::kWaiting, "no frame yet");
  if (now - last_fresh_ > options_.frame_timeout) {
    stale_ = true;
    fresh_since_stale_ = 0;
    stepped_since_stale_ = false;
    return emergency(SafetyState::kStopped, "frames stale");
  }
  if (stale_) {
    if (!stepped_since_stale_) return emergency(SafetyState::kStopped, "frames stale: waiting for fresh frames");
    stale_ = false;
  }
  if (!have_target_) return emergency(SafetyState::kWaiting, "no policy step yet");
  Twist2 want;
  if (options_.lost_steps > 0 && unseen_ >= options_.lost_steps) {
    // As fast as the search speed allows, and never faster than lets the turn stop, within
    // the acceleration limit, at the search angle.
    const double left = options_.search_angle - searched_;
    if (left > 1e-3) {
      set(SafetyState::kSearching, "person lost: searching");
      const double w = std::min(options_.search_speed, std::sqrt(2.0 * options_.limits.max_angular_accel * left));
      want = {0.0, last_bearing_ >= 0 ? w : -w};
    } else {
      set(SafetyState::kStopped, "person lost");
    }
  } else {
    set(SafetyState::kFollowing, "policy");
    want = target_;
    if (options_.between == Between::kRamp) {
      const double s = std::clamp((now - target_time_) / options_.control_period, 0.0, 1.0);
      want = {ramp_from_.linear + (target_.linear - ramp_from_.linear) * s,
              ramp_from_.angular + (target_.angular - ramp_from_.angular) * s};
    }
  }
  out_ = limited(want, dt);
  out_time_ = now;
  return out_;
}

}  // namespace follow::deploy
