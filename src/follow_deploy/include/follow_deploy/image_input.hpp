#pragma once
// A live camera's frames into what the policy was trained on: 128x128 rgb8 over the
// training camera's 58 degrees. Any of ROS's 8-bit colour encodings, any resolution; the
// field of view is matched by cropping about the optical axis. Pure: no DDS, no torch.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "follow_episode/frame.hpp"

namespace follow::deploy {

enum class Encoding { kRgb8, kBgr8, kRgba8, kBgra8, kMono8 };

/// The encoding named as sensor_msgs/Image names it ("rgb8", ...); nothing for others.
std::optional<Encoding> parse_encoding(std::string_view name);
int channels(Encoding e);

/// A frame as it came: sensor_msgs/Image's fields, the bytes not copied.
struct ImageView {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t step = 0;  ///< bytes a row, padding included
  std::string_view encoding;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;  ///< bytes of data
};

/// Why the frame cannot be used, in a few words naming the field ("" when it can): an
/// unknown encoding, an empty or huge image, a step shorter than a row, data that is not
/// step x height bytes.
std::string check_image(const ImageView& image);

/// How the rows are matched when the camera's vertical field of view, over the cropped
/// width, is narrower than the policy's (a 4:3 camera at 58 degrees horizontal has 45):
/// stretch the rows there are, or pad with the edge rows to keep the geometry.
enum class VerticalFit { kStretch, kPad };

struct InputOptions {
  double camera_hfov = 1.0123;  ///< rad, the camera's horizontal field of view
  double policy_hfov = 1.0123;  ///< rad, the training camera's (58 degrees, square frame)
  int out_width = 128;
  int out_height = 128;
  VerticalFit vertical = VerticalFit::kStretch;
};

/// The region of a width x height frame that covers the policy's field of view.
struct Crop {
  int x = 0, y = 0, width = 0, height = 0;
  int pad_rows = 0;        ///< rows added above and below (kPad) to make it square
  bool narrower = false;   ///< the camera's horizontal field is narrower than the policy's: all columns taken
  bool short_rows = false; ///< fewer rows than the policy's vertical field: stretched or padded
};
Crop plan_crop(int width, int height, const InputOptions& options);

/// Converts frames into `out`: tightly packed rgb8, out_width x out_height.
class FrameAdapter {
 public:
  explicit FrameAdapter(const InputOptions& options = {});
  /// "" on success, else why the frame was rejected (check_image's words); `out` is then
  /// untouched.
  std::string convert(const ImageView& image, episode::Frame& out);
  const InputOptions& options() const { return options_; }

 private:
  InputOptions options_;
};

/// OpenCV's worker threads (conversion and the person detector): the node keeps them to
/// `n` so that image work never takes every core from the robot's other processes.
void set_image_threads(int n);

}  // namespace follow::deploy
