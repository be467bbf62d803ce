#pragma once
// The classical vision follower: OpenCV's HOG person detector (Dalal-Triggs, the
// default people SVM) on the camera frame, the person's bearing from the box centre and
// the camera's field of view, the distance from the box height, and the oracle's
// controller on that estimate. What a user without learning would run.
#include <cstdint>
#include <memory>
#include <optional>

namespace follow::policies {

struct Detection {
  double bearing = 0.0;   ///< rad, positive to the left (ROS convention)
  double distance = 0.0;  ///< m, from the box height and the person's height
  double score = 0.0;     ///< SVM margin of the box
  int x = 0, y = 0, width = 0, height = 0;  ///< the box, in image pixels
};

struct VisionOptions {
  double horizontal_fov = 1.0123;  ///< rad, the camera's (58 degrees)
  double person_height = 1.7;      ///< m
  double hit_threshold = -0.8;     ///< SVM margin for a box (synthetic people score low)
  int lost_memory = 10;            ///< steps to keep turning toward the last bearing
};

class VisionFollower {
 public:
  explicit VisionFollower(const VisionOptions& options = {});
  ~VisionFollower();
  VisionFollower(const VisionFollower&) = delete;
  VisionFollower& operator=(const VisionFollower&) = delete;

  /// The best person box in an rgb8 frame, if any.
  std::optional<Detection> detect(const std::uint8_t* rgb, int width, int height);
  /// One of the paper's three actions (0 forward, 1 left, 2 right) for the next step: the
  /// oracle's rule on the detection; with none, turn toward where the person was last
  /// seen. Keeps that memory: call once a step, reset() at episode start.
  int action(const std::optional<Detection>& d);
  void reset();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  VisionOptions options_;
  std::optional<double> last_bearing_;
  double last_distance_ = 0.0;
  int lost_steps_ = 0;
};

}  // namespace follow::policies
