#pragma once
// PNG figures for the headless report commands (workspace maps, trajectory reference, shaper
// robustness): line/scatter plots and categorical raster maps drawn with QPainter into a QImage.
// Works without a display (uses Qt's offscreen platform when no GUI application exists).
// Not real-time code.

#include <string>
#include <utility>
#include <vector>

namespace dartcatch::report {

struct Series {
  std::string name;          ///< legend entry; empty = not in the legend
  std::vector<double> x, y;  ///< same length
  std::string color{};       ///< "#rrggbb"; empty = next colour of the palette
  bool points = false;       ///< draw markers instead of a line
  bool dashed = false;
};

struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  bool equal_aspect = false;  ///< same scale on both axes (paths in the plane)
};

/// Category raster over a regular grid, e.g. "feasible", "closed form fails", "infeasible".
struct CategoryMap {
  std::string title, x_label, y_label;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  int nx = 0, ny = 0;
  std::vector<int> cells;  ///< nx·ny category indices, row-major from y_min upwards; −1 = blank
  std::vector<std::pair<std::string, std::string>> legend;  ///< (label, "#rrggbb") per index
};

/// Saves panels in a grid with `columns` columns. Throws std::runtime_error if the file cannot
/// be written.
void save_plots(const std::string& png_path, const std::vector<LinePlot>& panels, int columns = 1,
                int panel_width = 640, int panel_height = 440);
void save_maps(const std::string& png_path, const std::vector<CategoryMap>& panels, int columns = 1,
               int panel_size = 440);

}  // namespace dartcatch::report
