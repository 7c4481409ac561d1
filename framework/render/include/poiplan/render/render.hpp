// Pictures, drawn with cairo and written as PNG (docs/scenes.md "Pictures").
//
// TopView is a view from above of a box of the world (x to the right, y up,
// metres on both axes). Layers are drawn in call order onto the plot; save()
// adds the frame, axes with ticks, the colour bar of the last field drawn, a
// legend of what was drawn and the title. Typical plan.png:
//
//   TopView view(map.bounds(), "forest medium, seed 7");
//   view.drawDistanceSlice(map, 1.5);           // colour ramp, invalid = grey
//   view.drawObstacles(scene.points, 1.5);      // the slice's obstacle cells, black
//   view.drawPois(pois);                        // dots
//   view.drawSearchPath(search_positions);      // orange
//   view.drawTrajectory(final_positions);       // green
//   view.drawStartGoal(start, goal);
//   view.save("plan.png");
//
// The same view draws the paper's Fig. 6 heat maps (drawDistanceError,
// drawGradientError); saveBarChart draws Fig. 7's histogram.
// Thread safety: a TopView is used by one thread at a time; distinct views are independent.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "poiplan/map.hpp"
#include "poiplan/types.hpp"

namespace poiplan::render {


/// A colour with components in [0, 1].
struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;
};

enum class ColourRamp {
  kDistance,  ///< near (red) through cream to far (blue): distance fields
  kError,     ///< light yellow (0) through orange to dark red (max): error fields
};
/// Colour of `t` in [0, 1] (clamped) on `ramp`.
Rgb rampColour(ColourRamp ramp, double t);

/// The neutral grey of cells where a field has no value.
inline constexpr Rgb kInvalidGrey{0.62, 0.62, 0.62};

class TopView {
 public:
  /// A view of the x-y extent of `bounds_W`. pixels_per_metre <= 0 picks a scale
  /// that makes the longer side of the plot 800 pixels.
  /// @throw std::invalid_argument when the extent is empty or the image would exceed 8000 px.
  explicit TopView(const Box3& bounds_W, std::string title = "", double pixels_per_metre = 0.0);
  ~TopView();
  TopView(TopView&&) noexcept;
  TopView& operator=(TopView&&) noexcept;
  TopView(const TopView&) = delete;
  TopView& operator=(const TopView&) = delete;

  /// map.distance() on a horizontal slice at height z: colours over [0, max_distance]
  /// (farther saturates), invalid answers grey. One query per cell of
  /// max(map.resolution(), 1 pixel).
  void drawDistanceSlice(const MapQueries& map, double z, double max_distance = 2.0);
  /// A field's error against the truth at one point (Eq. 14's e_d or Eq. 15's e_g, as
  /// sim::fieldError computes them); nothing where it is undefined.
  using ErrorField = std::function<std::optional<double>(const Vec3&)>;
  /// Eq. (14) e_d on a slice at cells of `cell_size`, over [0, max_error] m.
  void drawDistanceError(const ErrorField& e_d, double cell_size, double z,
                         double max_error = 5.0);
  /// Eq. (15) e_g on a slice, over [0, 2]; grey where undefined (a zero gradient, an invalid
  /// distance).
  void drawGradientError(const ErrorField& e_g, double cell_size, double z);
  /// Any scalar field on a slice at cells of `cell_size` [m]; `field` returns nothing where
  /// it is undefined (grey). `label` titles the colour bar ("distance [m]").
  void drawField(const std::function<std::optional<double>(const Vec3&)>& field, double z,
                 double lo, double hi, double cell_size, const std::string& label,
                 ColourRamp ramp);

  /// Obstacle points with |p.z - z| <= band / 2, as black cells of `cell_size`
  /// (band <= 0: one cell, i.e. the obstacle voxels of the slice's layer).
  void drawObstacles(const PointList& points_W, double z, double band = 0.0,
                     double cell_size = 0.1);
  /// Every point above `z_above` projected onto the ground, light grey (obstacles above or
  /// below a slice); a scene's ground slab is left out by passing its top.
  void drawFootprint(const PointList& points_W, double cell_size = 0.1,
                     double z_above = -std::numeric_limits<double>::infinity());
  void drawPois(const PointList& pois_W);
  /// A polyline with a dark halo so it reads on any background.
  void drawPath(const PointList& path_W, const Rgb& colour, const std::string& label,
                double width_px = 2.5);
  void drawSearchPath(const PointList& path_W);  ///< orange, "search path"
  void drawTrajectory(const PointList& path_W);  ///< green, "trajectory"
  void drawStartGoal(const Vec3& start_W, const Vec3& goal_W);

  /// Colour of the plot at a world position (before the chrome of save()); nothing outside.
  std::optional<Rgb> plotColour(const Vec3& p_W) const;
  /// Size of the picture save() writes [pixels].
  int width() const;
  int height() const;

  /// Writes the PNG atomically. @throw FileError when it cannot be written.
  void save(const std::string& png_path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One coloured series of a bar chart.
struct BarSeries {
  std::string name;
  std::vector<double> values;  ///< one per category
};

/// Grouped bars with a value label on each (the paper's Fig. 7b).
struct BarChart {
  std::string title, x_label, y_label;
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
  int value_decimals = 1;        ///< decimals of the labels on the bars
  std::string value_suffix;      ///< e.g. "%"
  int width = 800, height = 500; ///< [pixels]
};
/// @throw FileError when the file cannot be written; std::invalid_argument when a
/// series does not have one value per category.
void saveBarChart(const BarChart& chart, const std::string& png_path);

}  // namespace poiplan::render
