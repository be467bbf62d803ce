// Frames of every encoding ROS cameras send, at odd sizes and with padded rows, into the
// policy's 128x128 rgb8; the field of view matched by cropping; bad frames refused.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "follow_deploy/image_input.hpp"

namespace {

using follow::deploy::check_image;
using follow::deploy::Crop;
using follow::deploy::FrameAdapter;
using follow::deploy::ImageView;
using follow::deploy::InputOptions;
using follow::deploy::plan_crop;
using follow::deploy::VerticalFit;
using follow::episode::Frame;

constexpr double kDeg = M_PI / 180.0;

struct TestImage {
  std::uint32_t width, height, step;
  std::string encoding;
  std::vector<std::uint8_t> data;
  ImageView view() const { return {width, height, step, encoding, data.data(), data.size()}; }
};

// Every pixel the colour (r, g, b) written in the encoding's channel order, with `pad`
// bytes of garbage at the end of each row.
TestImage uniform(std::uint32_t w, std::uint32_t h, const std::string& enc, int r, int g, int b, std::uint32_t pad = 0) {
  const int ch = channels(*follow::deploy::parse_encoding(enc));
  TestImage t{w, h, w * static_cast<std::uint32_t>(ch) + pad, enc, {}};
  t.data.assign(static_cast<std::size_t>(t.step) * h, 0xAB);
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 0; x < w; ++x) {
      std::uint8_t* p = &t.data[y * t.step + x * static_cast<std::uint32_t>(ch)];
      const auto R = static_cast<std::uint8_t>(r), G = static_cast<std::uint8_t>(g), B = static_cast<std::uint8_t>(b);
      if (enc == "rgb8") { p[0] = R; p[1] = G; p[2] = B; }
      if (enc == "bgr8") { p[0] = B; p[1] = G; p[2] = R; }
      if (enc == "rgba8") { p[0] = R; p[1] = G; p[2] = B; p[3] = 17; }
      if (enc == "bgra8") { p[0] = B; p[1] = G; p[2] = R; p[3] = 17; }
      if (enc == "mono8") p[0] = R;
    }
  return t;
}

TEST(ImageInput, EveryEncodingAtAnOddSizeWithPaddedRowsBecomesThePolicysRgb8) {
  InputOptions o;
  o.camera_hfov = 70 * kDeg;
  FrameAdapter adapter(o);
  for (const char* enc : {"rgb8", "bgr8", "rgba8", "bgra8", "mono8"}) {
    const bool mono = std::string(enc) == "mono8";
    const auto img = uniform(333, 251, enc, 200, mono ? 200 : 30, mono ? 200 : 10, 7);
    Frame out;
    ASSERT_EQ(adapter.convert(img.view(), out), "") << enc;
    EXPECT_EQ(out.width, 128u);
    EXPECT_EQ(out.height, 128u);
    ASSERT_EQ(out.rgb.size(), 128u * 128u * 3u);
    for (std::size_t i = 0; i < out.rgb.size(); i += 3) {
      ASSERT_EQ(out.rgb[i], 200) << enc << " pixel " << i / 3;
      ASSERT_EQ(out.rgb[i + 1], mono ? 200 : 30) << enc;
      ASSERT_EQ(out.rgb[i + 2], mono ? 200 : 10) << enc;
    }
  }
}

TEST(ImageInput, AWideCameraIsCroppedToThePolicysFieldOfViewAboutTheAxis) {
  InputOptions o;
  o.camera_hfov = 90 * kDeg;  // the policy's is 58
  const Crop c = plan_crop(640, 640, o);
  const double f = 320.0 / std::tan(45 * kDeg);
  EXPECT_NEAR(c.width, 2 * f * std::tan(o.policy_hfov / 2), 1.0);
  EXPECT_EQ(c.height, c.width);  // square pixels, a square view
  EXPECT_EQ(c.x, (640 - c.width) / 2);
  EXPECT_FALSE(c.narrower);
  EXPECT_FALSE(c.short_rows);

  // A bright column at 20 degrees to the left lands where the training camera sees 20 degrees.
  TestImage img = uniform(640, 640, "rgb8", 0, 0, 0);
  const int col = static_cast<int>(std::lround(320 - f * std::tan(20 * kDeg)));
  for (std::uint32_t y = 0; y < 640; ++y)
    for (int dx = -2; dx <= 2; ++dx) img.data[y * img.step + static_cast<std::uint32_t>(col + dx) * 3] = 255;
  FrameAdapter adapter(o);
  Frame out;
  ASSERT_EQ(adapter.convert(img.view(), out), "");
  int best = 0, best_v = -1;
  for (int x = 0; x < 128; ++x)
    if (out.rgb[static_cast<std::size_t>(64 * 128 + x) * 3] > best_v) best_v = out.rgb[static_cast<std::size_t>(64 * 128 + x) * 3], best = x;
  const double f_out = 64.0 / std::tan(o.policy_hfov / 2);
  EXPECT_NEAR(best + 0.5, 64 - f_out * std::tan(20 * kDeg), 1.5);
}

TEST(ImageInput, ANarrowerCameraGivesItsWholeWidthAndSaysSo) {
  InputOptions o;
  o.camera_hfov = 40 * kDeg;
  const Crop c = plan_crop(320, 320, o);
  EXPECT_TRUE(c.narrower);
  EXPECT_EQ(c.width, 320);
  EXPECT_EQ(c.x, 0);
}

TEST(ImageInput, AFourByThreeCameraIsShortOfRowsAndIsStretchedOrPadded) {
  InputOptions o;  // 58 degrees across 640 px: 45 degrees over 480 rows, the policy wants 58
  Crop c = plan_crop(640, 480, o);
  EXPECT_TRUE(c.short_rows);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_EQ(c.pad_rows, 0);
  o.vertical = VerticalFit::kPad;
  c = plan_crop(640, 480, o);
  EXPECT_EQ(c.pad_rows, 80);  // 640 rows in all, 80 above and below
  FrameAdapter adapter(o);
  Frame out;
  ASSERT_EQ(adapter.convert(uniform(640, 480, "bgr8", 9, 99, 199).view(), out), "");
  EXPECT_EQ(out.rgb[0], 9);
  EXPECT_EQ(out.rgb[2], 199);
}

TEST(ImageInput, BadFramesAreRefusedNamingTheFieldAndLeaveTheOutputAlone) {
  FrameAdapter adapter;
  Frame out;
  out.rgb = {1, 2, 3};
  auto expect_refused = [&](const TestImage& t, const char* words) {
    const std::string why = adapter.convert(t.view(), out);
    EXPECT_NE(why.find(words), std::string::npos) << why;
    EXPECT_EQ(check_image(t.view()), why);
    EXPECT_EQ(out.rgb, (std::vector<std::uint8_t>{1, 2, 3}));
  };
  TestImage t = uniform(64, 48, "rgb8", 1, 2, 3);
  t.encoding = "yuv422";
  expect_refused(t, "encoding 'yuv422'");
  t.encoding = "16UC1";
  expect_refused(t, "encoding '16UC1'");
  t = uniform(64, 48, "rgb8", 1, 2, 3);
  t.step = 100;  // a row of 64 rgb8 pixels is 192 bytes
  expect_refused(t, "step 100 is shorter than a row");
  t = uniform(64, 48, "bgra8", 1, 2, 3);
  t.data.resize(t.data.size() - 1);
  expect_refused(t, "not step x height");
  t = uniform(64, 48, "rgb8", 1, 2, 3);
  t.width = 0;
  expect_refused(t, "an empty image");
  t = uniform(64, 48, "mono8", 1, 2, 3);
  t.height = 100000;
  expect_refused(t, "more than 8192");
}

}  // namespace
