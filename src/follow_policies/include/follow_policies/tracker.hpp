#pragma once
// The classical follower that tracks, from frames alone: no learning, no ground truth.
//
// - It learns the person's colours from the first frame of an episode, where the protocol
//   puts them: straight ahead, `start_distance` m away (the robot starts behind the person,
//   facing them). The model is a hue-saturation histogram (a grey-level one for unsaturated
//   pixels) of the person against one of the rest of the frame; the person's top and
//   bottom rows in that frame are the reference for the distance.
// - Each frame it back-projects the ratio of the two (the posterior that a pixel is the
//   person's) and moves a window of the person's size at the last distance to the
//   centroid of the posterior inside it (mean shift). A window, unlike a blob, cannot grow
//   into a background of the person's colours.
// - The bearing comes from the window's centre and the pinhole; the distance from where the
//   person's top and bottom rows lie against the horizon, as against the first frame.
// - Both histograms adapt while the person is seen, the background's fast.
// - Lost, it turns toward where the person was last seen and searches the whole frame with
//   the colour model at a few distances; OpenCV's HOG people detector proposes boxes too.
// - The oracle's controller drives on the estimate.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace follow::policies {

struct TrackerOptions {
  double horizontal_fov = 1.0123;     ///< rad, the camera's
  double camera_height = 1.1;         ///< m, the optical centre above the floor (level camera)
  double start_distance = 2.0;        ///< m, where the person stands in the first frame
  double step_duration = 0.5;         ///< s an action lasts: how far the robot's own turn moves the view
  double person_rate = 0.02;          ///< how fast the person's histogram adapts, a frame
  double background_rate = 0.3;       ///< how fast the background's does
  double max_approach = 0.5;          ///< m the distance may change in a step
  double keep_share = 0.12;           ///< share of person pixels in the window that keeps the track
  double find_share = 0.3;            ///< share that finds the person again when lost
  bool hog_redetect = true;           ///< propose boxes with HOG while lost
};

struct Track {
  double bearing = 0.0;   ///< rad, positive to the left
  double distance = 0.0;  ///< m
  bool feet_visible = false;  ///< the person's lowest row is inside the frame
  int x = 0, y = 0, width = 0, height = 0;  ///< the window's columns, the person's rows, pixels
  int area = 0;           ///< pixels above one half in that box
  double share = 0.0;     ///< their share of the window at the distance tracked
  bool reacquired = false;  ///< found again after frames without it
};

class ColourTracker {
 public:
  explicit ColourTracker(const TrackerOptions& options = {});
  ~ColourTracker();
  ColourTracker(const ColourTracker&) = delete;
  ColourTracker& operator=(const ColourTracker&) = delete;

  /// The person in this rgb8 frame (top row first), if found. The first frame after
  /// construction or reset() initialises the model and is tracked from it.
  std::optional<Track> observe(const std::uint8_t* rgb, int width, int height);
  /// One of the paper's three actions (0 forward, 1 left, 2 right): the oracle's rule on the
  /// track; with none, a turn toward where the person was last seen. Call once a step.
  int action(const std::optional<Track>& track);
  /// A new episode: the next frame initialises the model again.
  void reset();

  /// The posterior, 0-255, of every pixel of the last frame observed (for inspection).
  const std::vector<std::uint8_t>& posterior() const { return posterior_; }
  bool initialised() const { return initialised_; }

  static constexpr int kBins = 64;  ///< 16 hues x 3 saturations, then 16 grey levels

 private:
  struct Impl;
  using Histogram = std::array<double, kBins>;
  struct Geometry {
    int width = 0, height = 0;
    double focal = 1.0;  ///< px
  };
  struct Window {
    int x0 = 0, y0 = 0, x1 = 1, y1 = 1;  ///< [x0, x1) x [y0, y1)
  };
  void initialise();
  void back_project();
  std::optional<std::pair<int, int>> person_rows(int x0, int x1, int y0, int y1) const;
  Window window_at(double x, double distance) const;
  double share(const Window& w) const;
  std::optional<Track> follow_window(double x, double distance, double min_share, bool known_distance = true);
  std::optional<Track> search();
  double estimate_distance(const Track& t, double previous, bool known) const;
  void adapt(const Track& t, double person_rate, double background_rate);

  TrackerOptions options_;
  std::unique_ptr<Impl> impl_;
  Geometry geometry_;
  Histogram person_{}, background_{};
  std::vector<std::uint8_t> bins_, posterior_;
  bool initialised_ = false;
  struct Start {  // the first frame: the person's rows and width, px
    int top = 0, bottom = 0;
    double width = 1.0;
  } start_;
  std::optional<Track> last_;  ///< the person as last found, where the search turns toward once lost
  double last_turn_ = 0.0;  ///< rad the last action turns the robot by
  double drift_ = 0.0;      ///< rad the person moved across the view by themselves in the last step
  int search_turn_ = 1;     ///< the action that searches while the person is lost
  int lost_steps_ = 0;
};

}  // namespace follow::policies
