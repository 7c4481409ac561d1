#include "poiplan/render/render.hpp"

#include "canvas.hpp"

#include <cairo.h>
#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <unordered_set>

#include "poiplan/error.hpp"
#include "poiplan/map.hpp"
#include "poiplan/io/trajectory_io.hpp"

namespace poiplan::render {

using namespace canvas;

using namespace poiplan::io;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kAutoPlotPixels = 800;
constexpr int kMaxPlotPixels = 8000;

// Layout of the chrome around the plot [pixels].
constexpr int kMarginLeft = 72, kMarginBottom = 56, kMarginTop = 46, kPanelWidth = 200;
constexpr int kLegendRow = 22;

constexpr Rgb kSearchOrange{1.0, 0.55, 0.0};
constexpr Rgb kTrajectoryGreen{0.10, 0.75, 0.25};
constexpr Rgb kPoiPurple{0.60, 0.10, 0.80};
constexpr Rgb kObstacleBlack{0.0, 0.0, 0.0};
constexpr Rgb kFootprintGrey{0.74, 0.74, 0.78};
constexpr Rgb kHalo{0.12, 0.12, 0.12};
constexpr Rgb kSeriesPalette[] = {
    {0.27, 0.46, 0.71}, {0.93, 0.55, 0.20}, {0.36, 0.65, 0.30}, {0.60, 0.40, 0.70}, {0.80, 0.30, 0.30}};

struct Stop {
  double t;
  Rgb c;
};
// Distance: red (touching) via salmon and cream to blue (far), a ColorBrewer RdYlBu-like ramp
// without greens, so the green trajectory and orange search path stay distinct from it.
constexpr Stop kDistanceStops[] = {{0.00, {0.75, 0.11, 0.16}},
                                   {0.25, {0.96, 0.50, 0.36}},
                                   {0.50, {0.99, 0.90, 0.72}},
                                   {0.75, {0.62, 0.79, 0.90}},
                                   {1.00, {0.23, 0.40, 0.68}}};
// Error: light (no error) to dark red (large), a YlOrRd-like ramp.
constexpr Stop kErrorStops[] = {{0.00, {1.00, 1.00, 0.85}},
                                {0.25, {0.99, 0.85, 0.46}},
                                {0.50, {0.99, 0.55, 0.24}},
                                {0.75, {0.89, 0.18, 0.11}},
                                {1.00, {0.45, 0.00, 0.15}}};

template <std::size_t N>
Rgb interpolate(const Stop (&stops)[N], double t) {
  t = std::clamp(std::isfinite(t) ? t : 1.0, 0.0, 1.0);
  for (std::size_t i = 1; i < N; ++i) {
    if (t <= stops[i].t) {
      const double f = (t - stops[i - 1].t) / (stops[i].t - stops[i - 1].t);
      const Rgb& a = stops[i - 1].c;
      const Rgb& b = stops[i].c;
      return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
    }
  }
  return stops[N - 1].c;
}

std::uint32_t argb(const Rgb& c, double alpha = 1.0) {
  const auto byte = [](double v) {
    return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  };
  // CAIRO_FORMAT_ARGB32 is premultiplied, native-endian 0xAARRGGBB.
  return (byte(alpha) << 24) | (byte(c.r * alpha) << 16) | (byte(c.g * alpha) << 8) |
         byte(c.b * alpha);
}

/// A raster of cells to paint into the plot with nearest-neighbour scaling.
class CellImage {
 public:
  CellImage(int nx, int ny) : surface_(makeSurface(nx, ny)), nx_(nx), ny_(ny) {
    cairo_surface_flush(surface_.get());
    data_ = cairo_image_surface_get_data(surface_.get());
    stride_ = cairo_image_surface_get_stride(surface_.get());
    for (int j = 0; j < ny; ++j)
      std::fill_n(reinterpret_cast<std::uint32_t*>(data_ + j * stride_), nx, 0u);
  }
  /// (i, j) with j counted from the top row.
  void set(int i, int j, std::uint32_t pixel) {
    if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return;
    reinterpret_cast<std::uint32_t*>(data_ + j * stride_)[i] = pixel;
  }
  cairo_surface_t* done() {
    cairo_surface_mark_dirty(surface_.get());
    return surface_.get();
  }

 private:
  SurfacePtr surface_;
  int nx_, ny_;
  unsigned char* data_ = nullptr;
  int stride_ = 0;
};

}  // namespace

Rgb rampColour(ColourRamp ramp, double t) {
  return ramp == ColourRamp::kDistance ? interpolate(kDistanceStops, t) : interpolate(kErrorStops, t);
}

// --------------------------------------------------------------- TopView ---

struct TopView::Impl {
  enum class Kind { kSwatch, kLine, kDot };
  struct LegendEntry {
    Kind kind;
    Rgb colour;
    std::string label;
  };
  struct ColourBar {
    double lo, hi;
    std::string label;
    ColourRamp ramp;
  };

  double x0, y0, x1, y1;  // world extent
  double ppm;
  int plot_w, plot_h;
  std::string title;
  SurfacePtr plot;
  ContextPtr cr;
  std::vector<LegendEntry> legend;
  std::optional<ColourBar> bar;

  double px(double x) const { return (x - x0) * ppm; }
  double py(double y) const { return (y1 - y) * ppm; }

  void addLegend(Kind kind, const Rgb& colour, const std::string& label) {
    for (const auto& e : legend)
      if (e.label == label) return;
    legend.push_back({kind, colour, label});
  }

  /// Paints `image` (cells of `cell` m, its top-left corner at world (wx, wy)) into the plot.
  void paintCells(cairo_surface_t* image, double wx, double wy, double cell) {
    cairo_save(cr.get());
    cairo_translate(cr.get(), px(wx), py(wy));
    cairo_scale(cr.get(), cell * ppm, cell * ppm);
    cairo_set_source_surface(cr.get(), image, 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr.get()), CAIRO_FILTER_NEAREST);
    cairo_paint(cr.get());
    cairo_restore(cr.get());
  }

  /// Marks the cells (of `cell` m, anchored at the lower-left corner of the view like a
  /// map's voxels) that hold a kept point.
  void paintPoints(const PointList& points, const std::function<bool(const Vec3&)>& keep,
                   double cell, const Rgb& colour) {
    cell = std::max(cell, 1e-6);
    const int nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / cell - 1e-9)));
    const int ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / cell - 1e-9)));
    CellImage image(nx, ny);
    const std::uint32_t pixel = argb(colour);
    for (const auto& p : points) {
      if (!keep(p)) continue;
      const double i = std::floor((p.x() - x0) / cell), j = std::floor((p.y() - y0) / cell);
      if (i < 0 || j < 0 || i >= nx || j >= ny) continue;
      image.set(static_cast<int>(i), ny - 1 - static_cast<int>(j), pixel);
    }
    paintCells(image.done(), x0, y0 + ny * cell, cell);
  }
};

TopView::TopView(const Box3& bounds, std::string title, double pixels_per_metre)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.x0 = bounds.min().x();
  m.y0 = bounds.min().y();
  m.x1 = bounds.max().x();
  m.y1 = bounds.max().y();
  const double w = m.x1 - m.x0, h = m.y1 - m.y0;
  if (!(w > 0.0) || !(h > 0.0) || !std::isfinite(w) || !std::isfinite(h))
    throw std::invalid_argument("TopView: the bounds have an empty x-y extent");
  m.ppm = pixels_per_metre > 0.0 ? pixels_per_metre : kAutoPlotPixels / std::max(w, h);
  const double pw = std::ceil(w * m.ppm), ph = std::ceil(h * m.ppm);
  if (pw > kMaxPlotPixels || ph > kMaxPlotPixels)
    throw std::invalid_argument(fmt::format(
        "TopView: {:g} x {:g} m at {:g} px/m is larger than {} px; lower pixels_per_metre", w, h,
        m.ppm, kMaxPlotPixels));
  m.plot_w = std::max(1, static_cast<int>(pw));
  m.plot_h = std::max(1, static_cast<int>(ph));
  m.title = std::move(title);
  m.plot = makeSurface(m.plot_w, m.plot_h);
  m.cr.reset(cairo_create(m.plot.get()));
  cairo_set_source_rgb(m.cr.get(), 1, 1, 1);
  cairo_paint(m.cr.get());
}

TopView::~TopView() = default;
TopView::TopView(TopView&&) noexcept = default;
TopView& TopView::operator=(TopView&&) noexcept = default;

void TopView::drawField(const std::function<std::optional<double>(const Vec3&)>& field, double z,
                        double lo, double hi, double cell_size, const std::string& label,
                        ColourRamp ramp) {
  Impl& m = *impl_;
  const double cell = std::max(cell_size, 1.0 / m.ppm);  // never more than one query per pixel
  const int nx = std::max(1, static_cast<int>(std::ceil((m.x1 - m.x0) / cell - 1e-9)));
  const int ny = std::max(1, static_cast<int>(std::ceil((m.y1 - m.y0) / cell - 1e-9)));
  CellImage image(nx, ny);
  bool any_invalid = false;
  const double span = hi > lo ? hi - lo : 1.0;
  const std::uint32_t grey = argb(kInvalidGrey);
  // Cells are anchored at the lower-left corner of the bounds, where a map's voxels start.
  for (int jb = 0; jb < ny; ++jb) {
    const double y = m.y0 + (jb + 0.5) * cell;
    for (int i = 0; i < nx; ++i) {
      const double x = m.x0 + (i + 0.5) * cell;
      const std::optional<double> v = field(Vec3(x, y, z));
      if (!v || !std::isfinite(*v)) {
        any_invalid = any_invalid || !v;
        image.set(i, ny - 1 - jb, v ? argb(rampColour(ramp, 1.0)) : grey);
        continue;
      }
      image.set(i, ny - 1 - jb, argb(rampColour(ramp, (*v - lo) / span)));
    }
  }
  m.paintCells(image.done(), m.x0, m.y0 + ny * cell, cell);
  m.bar = Impl::ColourBar{lo, hi, label, ramp};
  if (any_invalid) m.addLegend(Impl::Kind::kSwatch, kInvalidGrey, "no value");
}

void TopView::drawDistanceSlice(const MapQueries& map, double z, double max_distance) {
  drawField(
      [&map](const Vec3& p) -> std::optional<double> {
        const DistanceResult d = map.distance(p);
        if (!d.valid) return std::nullopt;
        return d.distance;
      },
      z, 0.0, max_distance, map.resolution(), fmt::format("distance [m] at z = {:g} m", z),
      ColourRamp::kDistance);
}

void TopView::drawDistanceError(const ErrorField& e_d, double cell_size, double z,
                                double max_error) {
  drawField(e_d, z, 0.0, max_error, cell_size, fmt::format("e_d [m] at z = {:g} m", z),
            ColourRamp::kError);
}

void TopView::drawGradientError(const ErrorField& e_g, double cell_size, double z) {
  drawField(e_g, z, 0.0, 2.0, cell_size, fmt::format("e_g at z = {:g} m", z), ColourRamp::kError);
}

void TopView::drawObstacles(const PointList& points, double z, double band, double cell_size) {
  const double half = 0.5 * (band > 0.0 ? band : cell_size);
  impl_->paintPoints(points, [&](const Vec3& p) { return std::fabs(p.z() - z) <= half + 1e-9; },
                     cell_size, kObstacleBlack);
  impl_->addLegend(Impl::Kind::kSwatch, kObstacleBlack,
                   fmt::format("obstacles at z = {:g} m", z));
}

void TopView::drawFootprint(const PointList& points, double cell_size, double z_above) {
  impl_->paintPoints(
      points, [z_above](const Vec3& p) { return p.z() > z_above; }, cell_size, kFootprintGrey);
  impl_->addLegend(Impl::Kind::kSwatch, kFootprintGrey,
                   std::isfinite(z_above) ? fmt::format("obstacles above {:g} m", z_above)
                                          : std::string("obstacles at any height"));
}

void TopView::drawPois(const PointList& pois) {
  Impl& m = *impl_;
  cairo_t* cr = m.cr.get();
  for (const auto& p : pois) {
    cairo_new_path(cr);
    cairo_arc(cr, m.px(p.x()), m.py(p.y()), 3.5, 0, 2 * kPi);
    setColour(cr, kPoiPurple);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  }
  m.addLegend(Impl::Kind::kDot, kPoiPurple, fmt::format("POIs ({})", pois.size()));
}

void TopView::drawPath(const PointList& path, const Rgb& colour, const std::string& label,
                       double width_px) {
  Impl& m = *impl_;
  cairo_t* cr = m.cr.get();
  if (path.size() >= 2) {
    cairo_save(cr);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (int pass = 0; pass < 2; ++pass) {
      cairo_new_path(cr);
      cairo_move_to(cr, m.px(path[0].x()), m.py(path[0].y()));
      for (std::size_t i = 1; i < path.size(); ++i) cairo_line_to(cr, m.px(path[i].x()), m.py(path[i].y()));
      if (pass == 0) {
        setColour(cr, kHalo, 0.85);
        cairo_set_line_width(cr, width_px + 2.5);
      } else {
        setColour(cr, colour);
        cairo_set_line_width(cr, width_px);
      }
      cairo_stroke(cr);
    }
    cairo_restore(cr);
  }
  m.addLegend(Impl::Kind::kLine, colour, label);
}

void TopView::drawSearchPath(const PointList& path) { drawPath(path, kSearchOrange, "search path"); }

void TopView::drawTrajectory(const PointList& path) {
  drawPath(path, kTrajectoryGreen, "trajectory", 3.0);
}

void TopView::drawStartGoal(const Vec3& start, const Vec3& goal) {
  Impl& m = *impl_;
  cairo_t* cr = m.cr.get();
  for (const auto& [p, letter] : {std::pair<Vec3, const char*>{start, "S"}, {goal, "G"}}) {
    const double x = m.px(p.x()), y = m.py(p.y());
    cairo_new_path(cr);
    cairo_arc(cr, x, y, 8, 0, 2 * kPi);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
    text(cr, letter, x, y, 11, 0.5, 0.5, true);
  }
}

std::optional<Rgb> TopView::plotColour(const Vec3& p) const {
  const Impl& m = *impl_;
  const auto i = static_cast<int>(std::floor(m.px(p.x())));
  const auto j = static_cast<int>(std::floor(m.py(p.y())));
  if (i < 0 || j < 0 || i >= m.plot_w || j >= m.plot_h) return std::nullopt;
  cairo_surface_flush(m.plot.get());
  const unsigned char* data = cairo_image_surface_get_data(m.plot.get());
  const int stride = cairo_image_surface_get_stride(m.plot.get());
  const std::uint32_t v = reinterpret_cast<const std::uint32_t*>(data + j * stride)[i];
  const double a = ((v >> 24) & 0xff) / 255.0;
  if (a <= 0.0) return Rgb{0, 0, 0};
  return Rgb{((v >> 16) & 0xff) / 255.0 / a, ((v >> 8) & 0xff) / 255.0 / a, (v & 0xff) / 255.0 / a};
}

int TopView::width() const { return kMarginLeft + impl_->plot_w + kPanelWidth; }

int TopView::height() const {
  const Impl& m = *impl_;
  const int panel = (m.bar ? 290 : 0) + 30 + kLegendRow * static_cast<int>(m.legend.size());
  return kMarginTop + std::max(m.plot_h, panel) + kMarginBottom;
}

void TopView::save(const std::string& png_path) const {
  const Impl& m = *impl_;
  const int W = width(), H = height();
  SurfacePtr canvas = makeSurface(W, H);
  ContextPtr ctx(cairo_create(canvas.get()));
  cairo_t* cr = ctx.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double ox = kMarginLeft, oy = kMarginTop;
  cairo_surface_flush(m.plot.get());
  cairo_set_source_surface(cr, m.plot.get(), ox, oy);
  cairo_paint(cr);

  // Frame, ticks and axis labels.
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, ox - 0.5, oy - 0.5, m.plot_w + 1, m.plot_h + 1);
  cairo_stroke(cr);
  const double step = niceStep(std::max(m.x1 - m.x0, m.y1 - m.y0),
                               std::max(4.0, std::max(m.plot_w, m.plot_h) / 90.0));
  for (double x = std::ceil(m.x0 / step - 1e-9) * step; x <= m.x1 + 1e-9 * step; x += step) {
    const double X = ox + m.px(x);
    cairo_move_to(cr, X, oy + m.plot_h);
    cairo_line_to(cr, X, oy + m.plot_h + 5);
    cairo_stroke(cr);
    text(cr, tickLabel(x, step), X, oy + m.plot_h + 8, 11, 0.5, 0.0);
  }
  for (double y = std::ceil(m.y0 / step - 1e-9) * step; y <= m.y1 + 1e-9 * step; y += step) {
    const double Y = oy + m.py(y);
    cairo_move_to(cr, ox - 5, Y);
    cairo_line_to(cr, ox, Y);
    cairo_stroke(cr);
    text(cr, tickLabel(y, step), ox - 8, Y, 11, 1.0, 0.5);
  }
  text(cr, "x [m]", ox + 0.5 * m.plot_w, oy + m.plot_h + 28, 13, 0.5, 0.0);
  cairo_save(cr);
  cairo_translate(cr, 18, oy + 0.5 * m.plot_h);
  cairo_rotate(cr, -kPi / 2);
  text(cr, "y [m]", 0, 0, 13, 0.5, 0.5);
  cairo_restore(cr);
  if (!m.title.empty()) text(cr, m.title, ox, 14, 15, 0.0, 0.0, true);

  // Right panel: colour bar, then legend.
  const double panel_x = ox + m.plot_w + 22;
  double y = oy;
  if (m.bar) {
    const auto& b = *m.bar;
    text(cr, b.label, panel_x, y, 12, 0.0, 0.0);
    y += 22;
    const double bar_h = 240, bar_w = 18;
    for (int k = 0; k < static_cast<int>(bar_h); ++k) {
      setColour(cr, rampColour(b.ramp, 1.0 - (k + 0.5) / bar_h));  // high values at the top
      cairo_rectangle(cr, panel_x, y + k, bar_w, 1);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_rectangle(cr, panel_x - 0.5, y - 0.5, bar_w + 1, bar_h + 1);
    cairo_stroke(cr);
    const double bstep = niceStep(b.hi - b.lo, 5);
    for (double v = std::ceil(b.lo / bstep - 1e-9) * bstep; v <= b.hi + 1e-9 * bstep; v += bstep) {
      const double Y = y + bar_h * (1.0 - (v - b.lo) / (b.hi - b.lo));
      cairo_move_to(cr, panel_x + bar_w, Y);
      cairo_line_to(cr, panel_x + bar_w + 4, Y);
      cairo_stroke(cr);
      const bool top = v + bstep > b.hi + 1e-9 * bstep;  // the top value saturates: say so
      text(cr, tickLabel(v, bstep) + (top ? "+" : ""), panel_x + bar_w + 7, Y, 11, 0.0, 0.5);
    }
    y += bar_h + 28;
  }
  if (!m.legend.empty()) {
    y += 4;
    for (const auto& e : m.legend) {
      const double cy = y + kLegendRow / 2.0;
      switch (e.kind) {
        case Impl::Kind::kSwatch:
          setColour(cr, e.colour);
          cairo_rectangle(cr, panel_x, cy - 6, 18, 12);
          cairo_fill_preserve(cr);
          cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
          cairo_set_line_width(cr, 0.8);
          cairo_stroke(cr);
          break;
        case Impl::Kind::kLine:
          cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
          setColour(cr, kHalo, 0.85);
          cairo_set_line_width(cr, 5.5);
          cairo_move_to(cr, panel_x + 2, cy);
          cairo_line_to(cr, panel_x + 16, cy);
          cairo_stroke(cr);
          setColour(cr, e.colour);
          cairo_set_line_width(cr, 3.0);
          cairo_move_to(cr, panel_x + 2, cy);
          cairo_line_to(cr, panel_x + 16, cy);
          cairo_stroke(cr);
          break;
        case Impl::Kind::kDot:
          cairo_new_path(cr);
          cairo_arc(cr, panel_x + 9, cy, 4, 0, 2 * kPi);
          setColour(cr, e.colour);
          cairo_fill(cr);
          break;
      }
      cairo_set_source_rgb(cr, 0, 0, 0);
      text(cr, e.label, panel_x + 26, cy, 12, 0.0, 0.5);
      y += kLegendRow;
    }
  }
  savePng(canvas.get(), png_path);
}

// ------------------------------------------------------------- bar chart ---

void saveBarChart(const BarChart& chart, const std::string& png_path) {
  for (const auto& s : chart.series)
    if (s.values.size() != chart.categories.size())
      throw std::invalid_argument("saveBarChart: series '" + s.name + "' has " +
                                  std::to_string(s.values.size()) + " values for " +
                                  std::to_string(chart.categories.size()) + " categories");
  const int W = std::max(300, chart.width), H = std::max(200, chart.height);
  SurfacePtr canvas = makeSurface(W, H);
  ContextPtr ctx(cairo_create(canvas.get()));
  cairo_t* cr = ctx.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double left = 75, right = 20, top = 50, bottom = 60;
  const double pw = W - left - right, ph = H - top - bottom;

  double vmax = 0.0;
  for (const auto& s : chart.series)
    for (double v : s.values)
      if (std::isfinite(v)) vmax = std::max(vmax, v);
  if (!(vmax > 0.0)) vmax = 1.0;
  const double step = niceStep(vmax * 1.12, 6);  // headroom for the value labels
  const double ymax = std::ceil(vmax * 1.12 / step) * step;
  const auto Y = [&](double v) { return top + ph * (1.0 - v / ymax); };

  // Horizontal grid with labels.
  cairo_set_line_width(cr, 1.0);
  for (double v = 0.0; v <= ymax + 1e-9 * step; v += step) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, left, std::round(Y(v)) + 0.5);
    cairo_line_to(cr, left + pw, std::round(Y(v)) + 0.5);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, tickLabel(v, step), left - 8, Y(v), 11, 1.0, 0.5);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, left + 0.5, top);
  cairo_line_to(cr, left + 0.5, top + ph + 0.5);
  cairo_line_to(cr, left + pw, top + ph + 0.5);
  cairo_stroke(cr);

  const std::size_t nc = chart.categories.size(), ns = std::max<std::size_t>(1, chart.series.size());
  const double group = nc ? pw / static_cast<double>(nc) : pw;
  const double bar = group * 0.8 / static_cast<double>(ns);
  for (std::size_t c = 0; c < nc; ++c) {
    const double gx = left + group * static_cast<double>(c) + group * 0.1;
    for (std::size_t s = 0; s < chart.series.size(); ++s) {
      const double v = chart.series[s].values[c];
      const double x = gx + bar * static_cast<double>(s);
      if (std::isfinite(v) && v > 0.0) {
        setColour(cr, kSeriesPalette[s % std::size(kSeriesPalette)]);
        cairo_rectangle(cr, x + 1, Y(v), bar - 2, top + ph - Y(v));
        cairo_fill(cr);
      }
      cairo_set_source_rgb(cr, 0, 0, 0);
      const std::string label =
          std::isfinite(v) ? fmt::format("{:.{}f}{}", v, chart.value_decimals, chart.value_suffix)
                           : "n/a";
      text(cr, label, x + bar / 2, Y(std::isfinite(v) ? std::max(v, 0.0) : 0.0) - 4,
           bar > 40 ? 11 : 9, 0.5, 1.0);
    }
    text(cr, chart.categories[c], left + group * (static_cast<double>(c) + 0.5), top + ph + 8, 12,
         0.5, 0.0);
  }
  text(cr, chart.x_label, left + pw / 2, H - 22, 13, 0.5, 0.0);
  cairo_save(cr);
  cairo_translate(cr, 18, top + ph / 2);
  cairo_rotate(cr, -kPi / 2);
  text(cr, chart.y_label, 0, 0, 13, 0.5, 0.5);
  cairo_restore(cr);
  text(cr, chart.title, left, 16, 15, 0.0, 0.0, true);

  // Legend at the top right, inside the plot.
  double ly = top + 6;
  for (std::size_t s = 0; s < chart.series.size(); ++s) {
    const double lx = left + pw - 150;
    setColour(cr, kSeriesPalette[s % std::size(kSeriesPalette)]);
    cairo_rectangle(cr, lx, ly + 3, 16, 12);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, chart.series[s].name, lx + 24, ly + 9, 12, 0.0, 0.5);
    ly += 20;
  }
  savePng(canvas.get(), png_path);
}

}  // namespace poiplan::render
