#pragma once
// The safety layer between a policy and a robot's base, as a pure class on time handed
// in (seconds of a monotonic clock). Whatever the policy says, the command it gives:
//   - never exceeds the speed limits, and changes no faster than the acceleration limits
//     (an emergency stop excepted: e-stop, stale frames and shutdown command zero at once);
//   - is zero from the moment no fresh frame has come for frame_timeout (by receipt time;
//     a frame whose stamp is not newer than the last one's is not fresh), and resumes only
//     after resume_frames fresh frames and a policy step on them;
//   - is zero while an e-stop is latched: it latches on true and is released only by an
//     explicit false;
//   - turns in place (a bounded angle, toward where the person was last seen) once the
//     person estimate has missed the person lost_steps policy steps in a row, then stops
//     until the person is seen again or the state is reset;
//   - is zero after shutdown().
// Every state change is kept for the caller to publish and log.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

namespace follow::deploy {

struct Twist2 {
  double linear = 0.0;   ///< m/s forward
  double angular = 0.0;  ///< rad/s, positive turns left
};

struct Limits {
  double max_linear = 1.0;         ///< m/s forward (TIAGo's wheels: 0.0985 m x 10.15 rad/s)
  double max_reverse = 0.0;        ///< m/s backward: the policy never reverses
  double max_angular = 1.0;        ///< rad/s either way
  double max_linear_accel = 1.0;   ///< m/s^2
  double max_angular_accel = 2.0;  ///< rad/s^2
};

/// How the command moves between two policy steps: toward the new target as fast as the
/// acceleration limits allow (hold), or linearly over one control period (ramp).
enum class Between { kHold, kRamp };

struct SafetyOptions {
  Limits limits;
  double control_period = 0.5;   ///< s between policy steps
  double frame_timeout = 1.0;    ///< s without a fresh frame before stopping (two periods)
  int resume_frames = 2;         ///< fresh frames after a stale stop before moving again
  /// A frame whose header stamp is older than this (s, by the caller's wall clock) is not
  /// fresh; 0: not judged (the camera's clock and ours may differ, or run on sim time).
  double max_frame_age = 0.0;
  int lost_steps = 6;            ///< policy steps without the person before searching (0: never)
  double search_angle = 3.1416;  ///< rad turned in place, at most, while searching
  double search_speed = 0.5;     ///< rad/s of that turn
  Between between = Between::kHold;
  /// The longest interval one acceleration step may span (a command after a long pause
  /// still changes by at most this many seconds' worth).
  double max_accel_interval = 0.1;
};

enum class SafetyState : std::uint8_t { kWaiting = 0, kFollowing = 1, kSearching = 2, kStopped = 3 };
const char* to_string(SafetyState s);

/// One check of the options; "" when they are usable, else what is wrong.
std::string check_options(const SafetyOptions& o);

class SafetyLayer {
 public:
  explicit SafetyLayer(const SafetyOptions& options);

  /// A frame that passed the image checks arrived at `now`, stamped `stamp_ns` (its header),
  /// `age` seconds before the wall clock (NaN: unknown); false when it is not fresh (its
  /// stamp is not newer than the last fresh one's, or it is older than max_frame_age).
  bool frame(double now, std::int64_t stamp_ns, double age = std::numeric_limits<double>::quiet_NaN());
  /// The e-stop topic said `on` (true latches, false releases).
  void estop(bool on);
  /// The policy's command for the step on the last fresh frame (non-finite values are
  /// taken as zero and counted).
  void policy(double now, Twist2 target);
  /// The person estimate of that step: seen, and if so the bearing (rad, left positive).
  void person(bool seen, double bearing = 0.0);
  /// Clears the person-lost count and the search (a reset of the policy); not the e-stop.
  void reset();
  /// From now on every command is zero.
  void shutdown();

  /// The command to send at `now`; advances the acceleration limits' state. Call it at
  /// the publish rate and at every policy step.
  Twist2 command(double now);

  SafetyState state() const { return state_; }
  /// When the stale-frame stop falls due (the last fresh frame's receipt plus the
  /// timeout); nothing before the first fresh frame.
  std::optional<double> stale_at() const {
    if (!have_frame_) return std::nullopt;
    return last_fresh_ + options_.frame_timeout;
  }
  bool estopped() const { return estop_; }
  /// Why, in a few words: "e-stop", "frames stale", "person lost", "searching for the person", ...
  const std::string& reason() const { return reason_; }
  /// True once after each change of state or reason (for the caller's log line and status).
  bool take_change();
  int unseen_steps() const { return unseen_; }
  std::uint64_t non_finite_targets() const { return non_finite_; }
  std::uint64_t stale_stamps() const { return stale_stamps_; }
  const SafetyOptions& options() const { return options_; }

 private:
  void set(SafetyState s, const std::string& why);
  Twist2 limited(Twist2 target, double dt) const;

  SafetyOptions options_;
  SafetyState state_ = SafetyState::kWaiting;
  std::string reason_ = "no frame yet";
  bool changed_ = true;
  bool shutdown_ = false;
  bool estop_ = false;
  bool have_frame_ = false;
  double last_fresh_ = 0.0;
  std::int64_t last_stamp_ = 0;
  bool stale_ = false;           // stopped for stale frames, not yet resumed
  int fresh_since_stale_ = 0;
  bool stepped_since_stale_ = false;
  Twist2 target_;                // the policy's, limited to the speeds
  Twist2 ramp_from_;
  double target_time_ = 0.0;
  bool have_target_ = false;
  int unseen_ = 0;
  double last_bearing_ = 0.0;
  double searched_ = 0.0;        // rad turned while searching
  Twist2 out_;                   // the last command given
  double out_time_ = 0.0;
  bool have_out_ = false;
  std::uint64_t non_finite_ = 0;
  std::uint64_t stale_stamps_ = 0;
};

}  // namespace follow::deploy
