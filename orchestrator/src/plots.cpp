#include "orchestrator/plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace follow::orchestrator {

namespace {

// A "nice" tick step for a span: 1, 2 or 5 times a power of ten, about 5 ticks.
double tick_step(double span) {
  const double raw = span / 5.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}

std::string number(double v) {
  char b[32];
  if (std::abs(v) >= 10000 || (std::abs(v) < 0.01 && v != 0))
    std::snprintf(b, sizeof b, "%.2g", v);
  else
    std::snprintf(b, sizeof b, "%g", std::round(v * 100) / 100);
  return b;
}

void draw_panel(cv::Mat& img, const cv::Rect& area, const Panel& p) {
  const cv::Scalar ink(40, 40, 40), grid(225, 225, 225);
  const int left = 70, right = 20, top = 30, bottom = 45;
  const cv::Rect plot(area.x + left, area.y + top, area.width - left - right, area.height - top - bottom);
  cv::putText(img, p.title, {area.x + left, area.y + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55, ink, 1, cv::LINE_AA);
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& s : p.series)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  cv::rectangle(img, plot, ink, 1);
  if (x0 > x1) {
    cv::putText(img, "no data", {plot.x + plot.width / 2 - 30, plot.y + plot.height / 2}, cv::FONT_HERSHEY_SIMPLEX,
                0.5, ink, 1, cv::LINE_AA);
    return;
  }
  if (x1 - x0 < 1e-9) x1 = x0 + 1;
  if (y1 - y0 < 1e-9) {
    y0 -= 1;
    y1 += 1;
  }
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  auto px = [&](double x, double y) {
    return cv::Point(plot.x + static_cast<int>(std::lround((x - x0) / (x1 - x0) * plot.width)),
                     plot.y + plot.height - static_cast<int>(std::lround((y - y0) / (y1 - y0) * plot.height)));
  };
  for (int axis = 0; axis < 2; ++axis) {
    const double lo = axis ? y0 : x0, hi = axis ? y1 : x1, step = tick_step(hi - lo);
    for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9; t += step) {
      const cv::Point q = axis ? px(x0, t) : px(t, y0);
      if (axis) {
        cv::line(img, {plot.x + 1, q.y}, {plot.x + plot.width - 1, q.y}, grid, 1);
        cv::putText(img, number(t), {area.x + 5, q.y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1, cv::LINE_AA);
      } else {
        cv::line(img, {q.x, plot.y + 1}, {q.x, plot.y + plot.height - 1}, grid, 1);
        cv::putText(img, number(t), {q.x - 12, plot.y + plot.height + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1,
                    cv::LINE_AA);
      }
    }
  }
  cv::rectangle(img, plot, ink, 1);
  int baseline = 0;
  const int label_width = cv::getTextSize(p.xlabel, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline).width;
  cv::putText(img, p.xlabel, {std::max(area.x + 4, plot.x + plot.width / 2 - label_width / 2), area.y + area.height - 8},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
  cv::putText(img, p.ylabel, {area.x + left, area.y + top - 2 + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(110, 110, 110), 1, cv::LINE_AA);
  int legend_y = plot.y + 16;
  for (const auto& s : p.series) {
    const cv::Scalar colour(s.b, s.g, s.r);
    std::vector<cv::Point> line;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) line.push_back(px(s.x[i], s.y[i]));
    if (line.empty()) continue;
    if (s.points)
      for (const auto& q : line) cv::circle(img, q, line.size() <= 12 ? 5 : 2, colour, cv::FILLED, cv::LINE_AA);
    else
      cv::polylines(img, line, false, colour, 2, cv::LINE_AA);
    if (!s.label.empty()) {
      cv::line(img, {plot.x + plot.width - 170, legend_y - 4}, {plot.x + plot.width - 150, legend_y - 4}, colour, 2);
      cv::putText(img, s.label, {plot.x + plot.width - 145, legend_y}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1,
                  cv::LINE_AA);
      legend_y += 16;
    }
  }
}

}  // namespace

void write_plot(const std::string& path, const std::vector<Panel>& panels, int width, int panel_height) {
  cv::Mat img(static_cast<int>(panels.size()) * panel_height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < panels.size(); ++i)
    draw_panel(img, cv::Rect(0, static_cast<int>(i) * panel_height, width, panel_height), panels[i]);
  bool ok = false;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write the plot (" + e.msg + ")");
  }
  if (!ok) throw std::runtime_error(path + ": cannot write the plot");
}

std::vector<double> moving_average(const std::vector<double>& y, int window) {
  std::vector<double> out(y.size());
  double sum = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    sum += y[i];
    if (i >= static_cast<std::size_t>(window)) sum -= y[i - static_cast<std::size_t>(window)];
    out[i] = sum / static_cast<double>(std::min<std::size_t>(i + 1, static_cast<std::size_t>(window)));
  }
  return out;
}

}  // namespace follow::orchestrator
