#include "follow_policies/vision.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <vector>

#include "follow_policies/oracle.hpp"

namespace follow::policies {

namespace {
// The HOG window is 64 x 128 with the person about 96 px of its 128 (the training crops'
// margins); frames are padded so a person who fills the view still fits a window.
constexpr double kPersonShareOfBox = 0.75;
constexpr int kPad = 64;          // px of the upscaled frame
constexpr double kUpscale = 2.0;  // a person 4 m away is still a window tall
}  // namespace

struct VisionFollower::Impl {
  cv::HOGDescriptor hog;
  Impl() { hog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector()); }
};

VisionFollower::VisionFollower(const VisionOptions& options) : impl_(std::make_unique<Impl>()), options_(options) {}
VisionFollower::~VisionFollower() = default;

std::optional<Detection> VisionFollower::detect(const std::uint8_t* rgb, int width, int height) {
  const cv::Mat frame(height, width, CV_8UC3, const_cast<std::uint8_t*>(rgb));
  cv::Mat grey, big, padded;
  cv::cvtColor(frame, grey, cv::COLOR_RGB2GRAY);
  cv::resize(grey, big, {}, kUpscale, kUpscale, cv::INTER_LINEAR);
  cv::copyMakeBorder(big, padded, kPad, kPad, kPad, kPad, cv::BORDER_REPLICATE);
  std::vector<cv::Rect> boxes;
  std::vector<double> scores;
  impl_->hog.detectMultiScale(padded, boxes, scores, options_.hit_threshold, cv::Size(8, 8), cv::Size(0, 0), 1.05, 1);
  if (boxes.empty()) return std::nullopt;
  std::size_t best = 0;
  for (std::size_t i = 1; i < boxes.size(); ++i)
    if (scores[i] > scores[best]) best = i;
  const cv::Rect p = boxes[best];  // in the padded, upscaled frame
  const cv::Rect b(static_cast<int>(std::lround((p.x - kPad) / kUpscale)), static_cast<int>(std::lround((p.y - kPad) / kUpscale)),
                   static_cast<int>(std::lround(p.width / kUpscale)), static_cast<int>(std::lround(p.height / kUpscale)));
  const double f = (width / 2.0) / std::tan(options_.horizontal_fov / 2.0);  // focal length, px
  Detection d;
  d.x = b.x;
  d.y = b.y;
  d.width = b.width;
  d.height = b.height;
  d.score = scores[best];
  const double cx = d.x + d.width / 2.0;
  d.bearing = std::atan2(width / 2.0 - cx, f);
  d.distance = f * options_.person_height / (kPersonShareOfBox * d.height);
  return d;
}

int VisionFollower::action(const std::optional<Detection>& d) {
  if (d) {
    last_bearing_ = d->bearing;
    last_distance_ = d->distance;
    lost_steps_ = 0;
    const Eigen::Vector3d person(d->distance * std::cos(d->bearing), d->distance * std::sin(d->bearing), 0.0);
    return oracle_action(episode::Pose2{0.0, 0.0, 0.0}, person);
  }
  ++lost_steps_;
  if (last_bearing_ && lost_steps_ <= options_.lost_memory) {
    // Seen ahead and far last: they walked out of the detector's range; seen close, the
    // figure outgrew the frame (the detector wants the whole body): hold the distance.
    if (std::abs(*last_bearing_) < 0.15 && last_distance_ > 2.0) return 0;
    return *last_bearing_ > 0 ? 1 : 2;
  }
  return 1;  // search: turn on the spot
}

void VisionFollower::reset() {
  last_bearing_.reset();
  lost_steps_ = 0;
}

}  // namespace follow::policies
