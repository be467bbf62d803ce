#pragma once
// PNG line plots drawn with OpenCV: what a run leaves beside its report (the paper's
// Figures 10-14, accumulated reward and episode length per episode, and Figure 7, the
// training curve).
#include <string>
#include <vector>

namespace follow::orchestrator {

struct Series {
  std::string label;
  std::vector<double> x, y;
  int r = 31, g = 119, b = 180;  ///< line colour
  bool points = false;           ///< dots instead of a line
};

struct Panel {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
};

/// Panels stacked vertically into one PNG at `path`; throws std::runtime_error naming the
/// file when it cannot be written. Empty series are skipped; a panel with no data says so.
void write_plot(const std::string& path, const std::vector<Panel>& panels, int width = 900, int panel_height = 320);

/// The moving average of `y` over `window` points (fewer at the start).
std::vector<double> moving_average(const std::vector<double>& y, int window);

}  // namespace follow::orchestrator
