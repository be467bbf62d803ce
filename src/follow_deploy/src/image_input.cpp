#include "follow_deploy/image_input.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

namespace follow::deploy {

std::optional<Encoding> parse_encoding(std::string_view name) {
  if (name == "rgb8") return Encoding::kRgb8;
  if (name == "bgr8") return Encoding::kBgr8;
  if (name == "rgba8") return Encoding::kRgba8;
  if (name == "bgra8") return Encoding::kBgra8;
  if (name == "mono8") return Encoding::kMono8;
  return std::nullopt;
}

int channels(Encoding e) {
  switch (e) {
    case Encoding::kRgb8:
    case Encoding::kBgr8:
      return 3;
    case Encoding::kRgba8:
    case Encoding::kBgra8:
      return 4;
    case Encoding::kMono8:
      return 1;
  }
  return 0;
}

std::string check_image(const ImageView& image) {
  const auto enc = parse_encoding(image.encoding);
  if (!enc) return "encoding '" + std::string(image.encoding.substr(0, 32)) + "' is not rgb8, bgr8, rgba8, bgra8 or mono8";
  if (image.width == 0 || image.height == 0) return "an empty image (" + std::to_string(image.width) + "x" + std::to_string(image.height) + ")";
  if (image.width > 8192 || image.height > 8192)
    return "an image of " + std::to_string(image.width) + "x" + std::to_string(image.height) + " (more than 8192 a side)";
  const std::uint64_t row = static_cast<std::uint64_t>(image.width) * static_cast<std::uint64_t>(channels(*enc));
  if (image.step < row)
    return "step " + std::to_string(image.step) + " is shorter than a row of " + std::to_string(image.width) + " " +
           std::string(image.encoding) + " pixels (" + std::to_string(row) + " bytes)";
  const std::uint64_t want = static_cast<std::uint64_t>(image.step) * image.height;
  if (image.size != want)
    return "data of " + std::to_string(image.size) + " bytes, not step x height = " + std::to_string(want);
  if (image.data == nullptr) return "no data";
  return "";
}

Crop plan_crop(int width, int height, const InputOptions& o) {
  Crop c;
  const double f = (width / 2.0) / std::tan(o.camera_hfov / 2.0);  // focal length, px (square pixels)
  const double want_w = 2.0 * f * std::tan(o.policy_hfov / 2.0);
  c.width = std::clamp(static_cast<int>(std::lround(want_w)), 1, width);
  c.narrower = want_w > width + 0.5;
  // The policy's frame is out_width x out_height over policy_hfov horizontally: the rows
  // that cover its vertical field over the cropped width.
  const double want_h = static_cast<double>(c.width) * o.out_height / o.out_width;
  c.height = std::clamp(static_cast<int>(std::lround(want_h)), 1, height);
  c.short_rows = want_h > height + 0.5;
  if (c.short_rows && o.vertical == VerticalFit::kPad)
    c.pad_rows = static_cast<int>(std::lround((want_h - height) / 2.0));
  c.x = (width - c.width) / 2;
  c.y = (height - c.height) / 2;
  return c;
}

void set_image_threads(int n) { cv::setNumThreads(n); }

FrameAdapter::FrameAdapter(const InputOptions& options) : options_(options) {}

std::string FrameAdapter::convert(const ImageView& image, episode::Frame& out) {
  if (auto why = check_image(image); !why.empty()) return why;
  const Encoding enc = *parse_encoding(image.encoding);
  const int type = enc == Encoding::kMono8 ? CV_8UC1 : (channels(enc) == 3 ? CV_8UC3 : CV_8UC4);
  const cv::Mat whole(static_cast<int>(image.height), static_cast<int>(image.width), type,
                      const_cast<std::uint8_t*>(image.data), image.step);
  const Crop c = plan_crop(static_cast<int>(image.width), static_cast<int>(image.height), options_);
  cv::Mat region = whole(cv::Rect(c.x, c.y, c.width, c.height));
  cv::Mat padded;
  if (c.pad_rows > 0) {
    cv::copyMakeBorder(region, padded, c.pad_rows, c.pad_rows, 0, 0, cv::BORDER_REPLICATE);
    region = padded;
  }
  cv::Mat small;
  cv::resize(region, small, cv::Size(options_.out_width, options_.out_height), 0, 0, cv::INTER_AREA);
  out.width = static_cast<std::uint32_t>(options_.out_width);
  out.height = static_cast<std::uint32_t>(options_.out_height);
  out.rgb.resize(static_cast<std::size_t>(options_.out_width) * options_.out_height * 3);
  cv::Mat rgb(options_.out_height, options_.out_width, CV_8UC3, out.rgb.data());
  switch (enc) {
    case Encoding::kRgb8: small.copyTo(rgb); break;
    case Encoding::kBgr8: cv::cvtColor(small, rgb, cv::COLOR_BGR2RGB); break;
    case Encoding::kRgba8: cv::cvtColor(small, rgb, cv::COLOR_RGBA2RGB); break;
    case Encoding::kBgra8: cv::cvtColor(small, rgb, cv::COLOR_BGRA2RGB); break;
    case Encoding::kMono8: cv::cvtColor(small, rgb, cv::COLOR_GRAY2RGB); break;
  }
  return "";
}

}  // namespace follow::deploy
