#include "actor_driver/scenario_map.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>

#include "actor_driver/script_player.hpp"

namespace follow::actor {
namespace {

cv::Scalar bgr(const scenario::Colour& c) { return {c.b * 255, c.g * 255, c.r * 255}; }

}  // namespace

cv::Mat draw_scenario_map(const scenario::Scenario& s, const MapOptions& o) {
  const std::vector<ScriptPlayer> players = script_players(s);
  const ScriptPlayer& player = players.front();
  Eigen::Vector4d e = s.world.extent_xy();
  for (const auto& pl : players)
    for (double t = 0; t < pl.duration(); t += 0.25) {
      const Eigen::Vector3d p = pl.at(t).X_WH.translation();
      e = {std::min(e[0], p.x()), std::min(e[1], p.y()), std::max(e[2], p.x()), std::max(e[3], p.y())};
    }
  const double x0 = e[0] - o.margin, y1 = e[3] + o.margin;
  const double ppm = o.pixels_per_metre;
  const int width = static_cast<int>(std::ceil((e[2] - e[0] + 2 * o.margin) * ppm - 1e-3));
  const int height = static_cast<int>(std::ceil((e[3] - e[1] + 2 * o.margin) * ppm - 1e-3)) + 40;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(245, 245, 245));
  auto px = [&](const Eigen::Vector3d& p) {
    return cv::Point(static_cast<int>(std::lround((p.x() - x0) * ppm)),
                     static_cast<int>(std::lround((y1 - p.y()) * ppm)) + 40);
  };
  // 1 m grid.
  for (double gx = std::ceil(x0); gx < x0 + width / ppm; gx += 1.0)
    cv::line(img, px({gx, y1, 0}), px({gx, y1 - height / ppm, 0}), cv::Scalar(225, 225, 225), 1);
  for (double gy = std::floor(y1); gy > y1 - height / ppm; gy -= 1.0)
    cv::line(img, px({x0, gy, 0}), px({x0 + width / ppm, gy, 0}), cv::Scalar(225, 225, 225), 1);
  for (const auto& solid : s.world.solids) {
    if (solid.role == scenario::SolidRole::kFloor) continue;
    const cv::Scalar fill = solid.role == scenario::SolidRole::kWall ? cv::Scalar(70, 70, 70) : bgr(solid.colour);
    if (solid.shape == scenario::SolidShape::kCylinder) {
      cv::circle(img, px(solid.X_WS.translation()), static_cast<int>(solid.size.x() / 2 * ppm), fill, cv::FILLED,
                 cv::LINE_AA);
      continue;
    }
    std::vector<cv::Point> corners;
    for (auto [cx, cy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
      corners.push_back(px(solid.X_WS * Eigen::Vector3d(cx * solid.size.x() / 2, cy * solid.size.y() / 2, 0)));
    cv::fillConvexPoly(img, corners, fill, cv::LINE_AA);
  }
  // The trajectories, one pass each: the first in full colour, its alternatives paler.
  for (std::size_t i = players.size(); i-- > 0;) {
    std::vector<cv::Point> path;
    for (double t = 0; t <= players[i].duration(); t += 0.1) path.push_back(px(players[i].at(t).X_WH.translation()));
    cv::polylines(img, path, players[i].script().loop, i == 0 ? cv::Scalar(200, 120, 30) : cv::Scalar(225, 190, 150),
                  i == 0 ? 2 : 1, cv::LINE_AA);
  }
  // Person and robot at the first episode's start.
  ActorEpisode episode(player);
  episode.reset(0.0, draw_variation(s.randomize, s.seed, 0));
  const PersonState person = episode.state_at(0.0);
  const Eigen::Isometry3d X_WR = robot_start(player, episode, s.robot_start, 0.0);
  auto arrow = [&](const Eigen::Isometry3d& X, const cv::Scalar& c) {
    cv::arrowedLine(img, px(X.translation()), px(X * Eigen::Vector3d(0.6, 0, 0)), c, 2, cv::LINE_AA, 0, 0.35);
  };
  cv::circle(img, px(person.X_WH.translation()), static_cast<int>(0.25 * ppm), cv::Scalar(40, 40, 220), cv::FILLED,
             cv::LINE_AA);
  arrow(person.X_WH, cv::Scalar(40, 40, 220));
  cv::circle(img, px(X_WR.translation()), static_cast<int>(0.27 * ppm), cv::Scalar(60, 160, 60), 2, cv::LINE_AA);
  arrow(X_WR, cv::Scalar(60, 160, 60));
  char title[256];
  if (players.size() > 1)
    std::snprintf(title, sizeof title, "%s: %zu loops, one per episode", s.name.c_str(),
                  players.size());
  else
    std::snprintf(title, sizeof title, "%s: %.1f m loop, %.0f s at %.2f m/s", s.name.c_str(), player.length(),
                  player.duration(), s.person_speed);
  cv::putText(img, title, {8, 26}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
  return img;
}

void write_scenario_map(const scenario::Scenario& s, const std::string& png_path, const MapOptions& options) {
  const cv::Mat img = draw_scenario_map(s, options);
  bool ok = false;
  try {
    ok = cv::imwrite(png_path, img);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(png_path + ": cannot write the map: " + e.what());
  }
  if (!ok) throw std::runtime_error(png_path + ": cannot write the map (does its folder exist?)");
}

}  // namespace follow::actor
