#pragma once
// A top-down map of a scenario: floor, walls, obstacles, the person's trajectory with
// its start and heading, and the robot's start.
#include <opencv2/core.hpp>
#include <string>

#include "follow_scenario/scenario.hpp"

namespace follow::actor {

struct MapOptions {
  double pixels_per_metre = 50.0;
  double margin = 0.5;  ///< m around the world's extent
};

/// Draws the map of `s` for its first episode's start (seeded variation).
cv::Mat draw_scenario_map(const scenario::Scenario& s, const MapOptions& options = {});

/// Draws and writes it as PNG; throws std::runtime_error naming the file on failure.
void write_scenario_map(const scenario::Scenario& s, const std::string& png_path, const MapOptions& options = {});

}  // namespace follow::actor
