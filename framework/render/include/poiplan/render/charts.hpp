// Charts for `poiplan bench` beyond render.hpp's bar chart: line charts with
// error bars (sweeps such as the paper's Fig. 5 and Fig. 9), grids of them,
// and tiles of existing pictures (Fig. 6). Drawn with cairo, written as PNG.
// Thread safety: independent calls may run concurrently.
#pragma once

#include <string>
#include <vector>

namespace poiplan::render {

/// One line: points (x[i], y[i]) with an optional half-height error bar err[i].
struct LineSeries {
  std::string name;
  std::vector<double> x, y, err;  ///< err empty or one per point; NaN points are skipped
};

struct LineChart {
  std::string title, x_label, y_label;
  std::vector<LineSeries> series;
  bool y_from_zero = true;  ///< include 0 on the y axis
  bool log_y = false;       ///< logarithmic y axis (positive values only)
  int width = 560, height = 380;  ///< [pixels]
};

/// @throw FileError when the file cannot be written; std::invalid_argument when a series'
/// x, y (and err) differ in length.
void saveLineChart(const LineChart& chart, const std::string& png_path);

/// Several line charts in a grid of `columns`, under one title.
void saveLineChartGrid(const std::vector<LineChart>& charts, int columns, const std::string& title,
                       const std::string& png_path);

/// Existing PNGs laid out in rows (each scaled to `cell_width` pixels wide), with a label
/// left of each row and a title on top. A missing file leaves its cell blank.
/// @throw FileError when the result cannot be written.
void tilePngs(const std::vector<std::vector<std::string>>& rows,
              const std::vector<std::string>& row_labels, const std::vector<std::string>& column_labels,
              const std::string& title, const std::string& png_path, int cell_width = 420);

}  // namespace poiplan::render
