#include "follow_policies/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "follow_episode/actions.hpp"
#include "follow_policies/oracle.hpp"
#include "follow_policies/vision.hpp"

namespace follow::policies {

namespace {
constexpr int kHues = 16, kSaturations = 3, kGreys = 16;
constexpr int kColourBins = kHues * kSaturations;
static_assert(kColourBins + kGreys == ColourTracker::kBins);
constexpr double kFloorShare = 1e-3;  // every bin's least share: no colour is impossible
constexpr double kTorsoTop = 1.2;     // m: every person's torso reaches this high
constexpr double kCoreHalfWidth = 0.12;  // m: the middle of a torso and its legs
constexpr double kPersonWidth = 0.5;  // m: shoulders and arms
constexpr double kRowShare = 0.25;    // a row with this share of person pixels is the person's

// OpenCV's 8-bit HSV: hue 0-179, saturation and value 0-255. Hue means little where the
// colour is near grey or dark; those pixels are binned by brightness alone.
std::uint8_t bin_of(const cv::Vec3b& hsv) {
  const int h = hsv[0], s = hsv[1], v = hsv[2];
  if (s >= 50 && v >= 30) return static_cast<std::uint8_t>((h * kHues / 180) * kSaturations + (s < 120 ? 0 : s < 190 ? 1 : 2));
  return static_cast<std::uint8_t>(kColourBins + v * kGreys / 256);
}

template <class Histogram>
void normalise(Histogram& h) {
  const double sum = std::accumulate(h.begin(), h.end(), 0.0);
  for (double& v : h) v = (sum > 0 ? v / sum : 1.0 / h.size()) * (1 - kFloorShare * h.size()) + kFloorShare;
}

template <class Histogram>
void blend(Histogram& into, const Histogram& from, double rate) {
  for (std::size_t i = 0; i < into.size(); ++i) into[i] = (1 - rate) * into[i] + rate * from[i];
}
}  // namespace

struct ColourTracker::Impl {
  cv::Mat hsv;
  cv::Mat person_mask;  // 1 where the posterior is above one half
  cv::Mat sum;          // its integral image: the share of person pixels in any box
  std::unique_ptr<VisionFollower> hog;

  int count(int x0, int y0, int x1, int y1) const {  // person pixels in [x0, x1) x [y0, y1)
    return sum.at<int>(y1, x1) - sum.at<int>(y0, x1) - sum.at<int>(y1, x0) + sum.at<int>(y0, x0);
  }
};

ColourTracker::ColourTracker(const TrackerOptions& options) : options_(options), impl_(std::make_unique<Impl>()) {
  if (options_.hog_redetect) impl_->hog = std::make_unique<VisionFollower>(VisionOptions{options_.horizontal_fov});
}
ColourTracker::~ColourTracker() = default;

void ColourTracker::reset() {
  initialised_ = false;
  last_.reset();
  last_turn_ = 0.0;
  drift_ = 0.0;
  search_turn_ = 1;
  lost_steps_ = 0;
}

std::optional<Track> ColourTracker::observe(const std::uint8_t* rgb, int width, int height) {
  if (width < 16 || height < 16) return std::nullopt;
  const cv::Mat frame(height, width, CV_8UC3, const_cast<std::uint8_t*>(rgb));
  cv::cvtColor(frame, impl_->hsv, cv::COLOR_RGB2HSV);
  bins_.resize(static_cast<std::size_t>(width) * height);
  for (int r = 0; r < height; ++r) {
    const auto* row = impl_->hsv.ptr<cv::Vec3b>(r);
    for (int c = 0; c < width; ++c) bins_[static_cast<std::size_t>(r) * width + c] = bin_of(row[c]);
  }
  geometry_ = {width, height, (width / 2.0) / std::tan(options_.horizontal_fov / 2.0)};
  const bool first = !initialised_;
  if (first) initialise();  // which back-projects the frame with the model it learns
  else back_project();

  std::optional<Track> t;
  if (first) {
    t = follow_window(width / 2.0, options_.start_distance, options_.keep_share);
  } else if (last_ && lost_steps_ == 0) {
    // Where the person should be after the robot's own turn since the last frame.
    // The person's own drift across the view carries on, damped.
    const double bearing = std::clamp(last_->bearing - last_turn_ + 0.5 * drift_, -1.4, 1.4);
    t = follow_window(width / 2.0 - geometry_.focal * std::tan(bearing), last_->distance, options_.keep_share);
    if (!t) t = search();
  } else {
    // Lost: the best window anywhere, at the last distance and a few others; then HOG's
    // best box, if the colour model agrees it holds the person.
    t = search();
    if (!t && impl_->hog) {
      if (const auto d = impl_->hog->detect(rgb, width, height))
        t = follow_window(d->x + d->width / 2.0, std::clamp(d->distance, 1.0, 5.0), options_.find_share, false);
    }
  }
  if (t) {
    drift_ = last_ && lost_steps_ == 0 && !first ? t->bearing - (last_->bearing - last_turn_) : 0.0;
    t->reacquired = lost_steps_ > 0;
    adapt(*t, options_.person_rate, options_.background_rate);
    last_ = t;
  }
  return t;
}

void ColourTracker::back_project() {
  std::array<std::uint8_t, kBins> p{};
  for (int b = 0; b < kBins; ++b)
    p[b] = static_cast<std::uint8_t>(std::lround(255 * person_[b] / (person_[b] + background_[b])));
  const int w = geometry_.width, h = geometry_.height;
  posterior_.resize(bins_.size());
  impl_->person_mask.create(h, w, CV_8U);
  for (int r = 0; r < h; ++r) {
    auto* row = impl_->person_mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < w; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * w + c;
      posterior_[i] = p[bins_[i]];
      row[c] = posterior_[i] > 127 ? 1 : 0;
    }
  }
  cv::integral(impl_->person_mask, impl_->sum, CV_32S);
}

void ColourTracker::initialise() {
  const auto [width, height, f] = geometry_;
  const double cx = width / 2.0, cy = height / 2.0, d0 = options_.start_distance;
  // The core: the middle of the torso and legs of anyone standing d0 straight ahead. The
  // background: everything clear of their outstretched arms.
  const int half = std::max(2, static_cast<int>(std::lround(f * kCoreHalfWidth / d0)));
  const int top = std::clamp(static_cast<int>(std::lround(cy - f * (kTorsoTop - options_.camera_height) / d0)), 0, height - 1);
  const int bottom = std::clamp(static_cast<int>(std::lround(cy + f * options_.camera_height / d0)), top, height - 1);
  const double clear = f * kPersonWidth / d0;
  Histogram core{}, rest{};
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c) {
      const std::uint8_t b = bins_[static_cast<std::size_t>(r) * width + c];
      if (std::abs(c + 0.5 - cx) <= half && r >= top && r <= bottom) core[b] += 1;
      else if (std::abs(c + 0.5 - cx) > clear) rest[b] += 1;
    }
  normalise(core);
  normalise(rest);
  person_ = core;
  background_ = rest;
  initialised_ = true;
  // The person's rows, from the core's columns: the reference for the distance.
  back_project();
  start_ = {};
  start_.width = f * kPersonWidth / d0;
  start_.top = 0;
  start_.bottom = height - 1;
  const int x0 = std::max(0, static_cast<int>(cx) - half), x1 = std::min(width, static_cast<int>(cx) + half);
  if (const auto rows = person_rows(x0, x1, 0, height)) {
    start_.top = rows->first;
    start_.bottom = rows->second;
  }
}

std::optional<std::pair<int, int>> ColourTracker::person_rows(int x0, int x1, int y0, int y1) const {
  const double need = kRowShare * (x1 - x0);
  int top = -1, bottom = -1;
  for (int r = y0; r < y1; ++r)
    if (impl_->count(x0, r, x1, r + 1) >= need) {
      if (top < 0) top = r;
      bottom = r;
    }
  if (top < 0) return std::nullopt;
  return std::make_pair(top, bottom);
}

ColourTracker::Window ColourTracker::window_at(double x, double distance) const {
  const auto [width, height, f] = geometry_;
  const double cy = height / 2.0, k = options_.start_distance / std::max(0.3, distance);
  Window w;
  const double half = std::max(2.0, 0.5 * start_.width * k);
  w.x0 = std::clamp(static_cast<int>(std::lround(x - half)), 0, width - 1);
  w.x1 = std::clamp(static_cast<int>(std::lround(x + half)), w.x0 + 1, width);
  w.y0 = std::clamp(static_cast<int>(std::lround(cy + (start_.top + 0.5 - cy) * k)), 0, height - 1);
  w.y1 = std::clamp(static_cast<int>(std::lround(cy + (start_.bottom + 0.5 - cy) * k)), w.y0 + 1, height);
  return w;
}

double ColourTracker::share(const Window& w) const {
  return static_cast<double>(impl_->count(w.x0, w.y0, w.x1, w.y1)) / ((w.x1 - w.x0) * (w.y1 - w.y0));
}

std::optional<Track> ColourTracker::follow_window(double x, double distance, double min_share, bool known_distance) {
  const auto [width, height, f] = geometry_;
  // Mean shift in columns: the window moves to the centroid of the posterior inside it.
  Window w = window_at(x, distance);
  for (int i = 0; i < 10; ++i) {
    double mass = 0, moment = 0;
    for (int r = w.y0; r < w.y1; ++r)
      for (int c = w.x0; c < w.x1; ++c) {
        const double p = std::max(0, posterior_[static_cast<std::size_t>(r) * width + c] - 127);
        mass += p;
        moment += p * (c + 0.5);
      }
    if (mass <= 0) return std::nullopt;
    const double next = moment / mass;
    const bool settled = std::abs(next - x) < 0.5;
    x = next;
    w = window_at(x, distance);
    if (settled) break;
  }
  if (share(w) < min_share) return std::nullopt;
  // The person's rows in the window's columns, looked for half a window above and below.
  const int extra = (w.y1 - w.y0) / 2;
  const auto rows = person_rows(w.x0, w.x1, std::max(0, w.y0 - extra), std::min(height, w.y1 + extra));
  if (!rows) return std::nullopt;
  Track t;
  t.x = w.x0;
  t.width = w.x1 - w.x0;
  t.y = rows->first;
  t.height = rows->second - rows->first + 1;
  t.area = impl_->count(w.x0, t.y, w.x1, t.y + t.height);
  t.share = share(w);
  t.feet_visible = rows->second < height - 1;
  t.bearing = std::atan2(width / 2.0 - x, f);
  t.distance = estimate_distance(t, distance, known_distance);
  return t;
}

std::optional<Track> ColourTracker::search() {
  const int width = geometry_.width;
  std::optional<Track> best;
  const double last = last_ ? last_->distance : options_.start_distance;
  for (double d : {last, 1.5, 2.5, 4.0}) {
    double best_share = 0;
    int best_x = -1;
    const Window probe = window_at(0, d);
    const int step = std::max(1, (probe.x1 - probe.x0) / 4);
    for (int x = 0; x < width; x += step) {
      const double s = share(window_at(x, d));
      if (s > best_share) best_share = s, best_x = x;
    }
    if (best_x < 0 || best_share < options_.find_share) continue;
    auto t = follow_window(best_x, d, options_.find_share, false);
    if (t && (!best || t->share > best->share)) best = t;
  }
  return best;
}

double ColourTracker::estimate_distance(const Track& t, double previous, bool known) const {
  // The person's top and bottom rows were, in the first frame, some way above or below the
  // horizon, d0 m away; a row moves toward the horizon as 1/distance. Each edge not cut by
  // the frame gives the distance, the two together the person's height in pixels does:
  // the median of those there are.
  const int height = geometry_.height;
  const double cy = height / 2.0, d0 = options_.start_distance;
  const int bottom = t.y + t.height - 1;
  const bool top_cut = t.y <= 0, bottom_cut = bottom >= height - 1;
  const bool start_top_cut = start_.top <= 0, start_bottom_cut = start_.bottom >= height - 1;
  std::vector<double> d;
  auto edge = [&](int start_row, int row) {
    const double then = cy - (start_row + 0.5), now = cy - (row + 0.5);  // px above the horizon
    if (std::abs(then) < 3.0 || std::abs(now) < 1.5 || (then > 0) != (now > 0)) return;
    d.push_back(d0 * then / now);
  };
  if (!top_cut && !start_top_cut) edge(start_.top, t.y);
  if (!bottom_cut && !start_bottom_cut) edge(start_.bottom, bottom);
  if (!top_cut && !bottom_cut && !start_top_cut && !start_bottom_cut)
    d.push_back(d0 * (start_.bottom - start_.top + 1.0) / t.height);
  if (d.empty()) {
    // The person's rows are cut where the first frame's were not: nearer than then.
    // The head above the frame: nearer than where the first frame's top row leaves it.
    if (top_cut && !start_top_cut) return std::min(previous, 0.9 * d0 * (cy - (start_.top + 0.5)) / cy);
    return previous;
  }
  std::sort(d.begin(), d.end());
  const double median = d.size() % 2 ? d[d.size() / 2] : 0.5 * (d[d.size() / 2 - 1] + d[d.size() / 2]);
  if (!known) return std::clamp(median, 0.3, 20.0);  // found again: nothing to hold it to
  // Neither the robot nor the person covers more than max_approach in a step: a jump is a
  // wrong edge (a background of the person's colours), and an unchecked one grows the window.
  return std::clamp(0.5 * (median + previous), previous - options_.max_approach, previous + options_.max_approach);
}

void ColourTracker::adapt(const Track& t, double person_rate, double background_rate) {
  // The person's histogram from their pixels in the window; the background's from
  // everything a window's width clear of it.
  const int width = geometry_.width, height = geometry_.height;
  Histogram in{}, out{};
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * width + c;
      const bool inside = c >= t.x && c < t.x + t.width && r >= t.y && r < t.y + t.height;
      if (inside && posterior_[i] > 127) in[bins_[i]] += 1;
      else if (c < t.x - t.width / 2 || c >= t.x + t.width + t.width / 2) out[bins_[i]] += 1;
    }
  normalise(in);
  normalise(out);
  blend(person_, in, person_rate);
  blend(background_, out, background_rate);
}

int ColourTracker::action(const std::optional<Track>& t) {
  int a = 1;
  if (t) {
    lost_steps_ = 0;
    const Eigen::Vector3d person(t->distance * std::cos(t->bearing), t->distance * std::sin(t->bearing), 0.0);
    a = oracle_action(episode::Pose2{0.0, 0.0, 0.0}, person);
  } else {
    ++lost_steps_;
    // Toward where they were last seen, as the robot's own turn since has moved it; and on.
    if (lost_steps_ == 1 && last_) search_turn_ = last_->bearing - last_turn_ > 0 ? 1 : 2;
    a = search_turn_;
  }
  last_turn_ = episode::kPaperActions[a].angular * options_.step_duration;
  return a;
}

}  // namespace follow::policies
