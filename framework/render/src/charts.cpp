// Line charts, chart grids and picture tiles (charts.hpp).
#include "poiplan/render/charts.hpp"

#include "canvas.hpp"

#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <tuple>
#include <stdexcept>

#include "poiplan/error.hpp"
#include "poiplan/render/render.hpp"
#include "poiplan/io/trajectory_io.hpp"

namespace fs = std::filesystem;

namespace poiplan::render {

using namespace canvas;

using namespace poiplan::io;

namespace {


// A palette that stays apart in print and for common colour-vision deficiencies (Okabe-Ito).
constexpr Rgb kPalette[] = {{0.00, 0.45, 0.70}, {0.90, 0.62, 0.00}, {0.00, 0.62, 0.45},
                            {0.80, 0.40, 0.00}, {0.35, 0.70, 0.90}, {0.80, 0.60, 0.70},
                            {0.45, 0.45, 0.45}, {0.94, 0.89, 0.26}};

void drawLineChart(cairo_t* cr, const LineChart& c, double ox, double oy, double W, double H) {
  for (const auto& s : c.series)
    if (s.x.size() != s.y.size() || (!s.err.empty() && s.err.size() != s.y.size()))
      throw std::invalid_argument("saveLineChart: series '" + s.name + "' has " +
                                  std::to_string(s.x.size()) + " x, " + std::to_string(s.y.size()) +
                                  " y and " + std::to_string(s.err.size()) + " error values");
  cairo_save(cr);
  cairo_translate(cr, ox, oy);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_rectangle(cr, 0, 0, W, H);
  cairo_fill(cr);
  const double left = 66, right = 14, top = 34, bottom = 46;
  const double pw = W - left - right, ph = H - top - bottom;

  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (const auto& s : c.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double e = s.err.empty() || !std::isfinite(s.err[i]) ? 0.0 : s.err[i];
      xlo = std::min(xlo, s.x[i]);
      xhi = std::max(xhi, s.x[i]);
      ylo = std::min(ylo, s.y[i] - e);
      yhi = std::max(yhi, s.y[i] + e);
    }
  const bool empty = !std::isfinite(xlo);
  if (empty) xlo = 0, xhi = 1, ylo = 0, yhi = 1;
  const bool log_y = c.log_y && ylo > 0;
  if (log_y) {
    ylo = std::pow(10.0, std::floor(std::log10(ylo)));
    yhi = std::pow(10.0, std::ceil(std::log10(yhi)));
  } else {
    if (c.y_from_zero) ylo = std::min(ylo, 0.0), yhi = std::max(yhi, 0.0);
    if (yhi - ylo < 1e-12) yhi = ylo + 1.0;
    yhi += 0.06 * (yhi - ylo);  // room for the legend line above the data
  }
  if (xhi - xlo < 1e-12) xlo -= 0.5, xhi += 0.5;
  const double xpad = 0.05 * (xhi - xlo);
  xlo -= xpad;
  xhi += xpad;
  const auto X = [&](double x) { return left + (x - xlo) / (xhi - xlo) * pw; };
  const auto Y = [&](double y) {
    const double t = log_y ? (std::log10(y) - std::log10(ylo)) / (std::log10(yhi) - std::log10(ylo))
                           : (y - ylo) / (yhi - ylo);
    return top + ph - t * ph;
  };

  // Grid and axes.
  cairo_set_line_width(cr, 1.0);
  std::vector<double> yt;
  if (log_y) {
    for (double v = ylo; v <= yhi * 1.0001; v *= 10.0) yt.push_back(v);
  } else {
    yt = niceTicks(ylo, yhi, 5);
  }
  for (double v : yt) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, left, Y(v));
    cairo_line_to(cr, left + pw, Y(v));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    text(cr, tickLabel(v, log_y ? v : niceStep(yhi - ylo, 5)), left - 6, Y(v), 11, 1.0, 0.5);
  }
  for (double v : niceTicks(xlo, xhi, 6)) {
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_move_to(cr, X(v), top + ph);
    cairo_line_to(cr, X(v), top + ph + 4);
    cairo_stroke(cr);
    text(cr, tickLabel(v, niceStep(xhi - xlo, 6)), X(v), top + ph + 7, 11, 0.5, 0.0);
  }
  cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
  cairo_rectangle(cr, left, top, pw, ph);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, c.title, W / 2, 8, 14, 0.5, 0.0, true);
  text(cr, c.x_label, left + pw / 2, H - 6, 12, 0.5, 1.0);
  text(cr, c.y_label, 6, top + ph / 2, 12, 0.5, 0.0, false, true);
  if (empty) text(cr, "no data", left + pw / 2, top + ph / 2, 13, 0.5, 0.5);

  // Series: error bars, lines, markers.
  cairo_rectangle(cr, left, top, pw, ph);
  cairo_clip(cr);
  for (std::size_t k = 0; k < c.series.size(); ++k) {
    const auto& s = c.series[k];
    const Rgb col = kPalette[k % std::size(kPalette)];
    cairo_set_source_rgb(cr, col.r, col.g, col.b);
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && (!log_y || s.y[i] > 0)) order.push_back(i);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.x[a] < s.x[b]; });
    cairo_set_line_width(cr, 1.2);
    for (std::size_t i : order) {
      if (s.err.empty() || !std::isfinite(s.err[i]) || s.err[i] <= 0) continue;
      const double lo = log_y ? std::max(ylo, s.y[i] - s.err[i]) : s.y[i] - s.err[i];
      cairo_move_to(cr, X(s.x[i]), Y(lo));
      cairo_line_to(cr, X(s.x[i]), Y(s.y[i] + s.err[i]));
      for (double y : {lo, s.y[i] + s.err[i]}) {
        cairo_move_to(cr, X(s.x[i]) - 4, Y(y));
        cairo_line_to(cr, X(s.x[i]) + 4, Y(y));
      }
      cairo_stroke(cr);
    }
    cairo_set_line_width(cr, 2.2);
    for (std::size_t j = 0; j < order.size(); ++j) {
      const std::size_t i = order[j];
      if (j == 0)
        cairo_move_to(cr, X(s.x[i]), Y(s.y[i]));
      else
        cairo_line_to(cr, X(s.x[i]), Y(s.y[i]));
    }
    cairo_stroke(cr);
    for (std::size_t i : order) {
      // A different marker per series so lines read without colour.
      const double x = X(s.x[i]), y = Y(s.y[i]), r = 4.0;
      switch (k % 3) {
        case 0: cairo_arc(cr, x, y, r, 0, 2 * M_PI); break;
        case 1: cairo_rectangle(cr, x - r, y - r, 2 * r, 2 * r); break;
        default:
          cairo_move_to(cr, x, y - r - 1);
          cairo_line_to(cr, x + r + 1, y + r);
          cairo_line_to(cr, x - r - 1, y + r);
          cairo_close_path(cr);
      }
      cairo_fill(cr);
    }
  }
  cairo_reset_clip(cr);

  // Legend, top left inside the plot.
  if (c.series.size() > 1 || (!c.series.empty() && !c.series[0].name.empty())) {
    double lw = 0;
    cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 11);
    for (const auto& s : c.series) {
      cairo_text_extents_t e;
      cairo_text_extents(cr, s.name.c_str(), &e);
      lw = std::max(lw, e.width);
    }
    const double bx = left + 8, by = top + 6, bh = 16.0 * static_cast<double>(c.series.size()) + 6;
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_rectangle(cr, bx, by, lw + 36, bh);
    cairo_fill(cr);
    for (std::size_t k = 0; k < c.series.size(); ++k) {
      const Rgb col = kPalette[k % std::size(kPalette)];
      const double y = by + 11 + 16.0 * static_cast<double>(k);
      cairo_set_source_rgb(cr, col.r, col.g, col.b);
      cairo_set_line_width(cr, 2.2);
      cairo_move_to(cr, bx + 4, y);
      cairo_line_to(cr, bx + 24, y);
      cairo_stroke(cr);
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      text(cr, c.series[k].name, bx + 29, y, 11, 0.0, 0.5);
    }
  }
  cairo_restore(cr);
}

}  // namespace

void saveLineChart(const LineChart& chart, const std::string& png_path) {
  const int W = std::max(240, chart.width), H = std::max(180, chart.height);
  SurfacePtr canvas = makeSurface(W, H);
  ContextPtr ctx(cairo_create(canvas.get()));
  drawLineChart(ctx.get(), chart, 0, 0, W, H);
  cairo_surface_flush(canvas.get());
  savePng(canvas.get(), png_path);
}

void saveLineChartGrid(const std::vector<LineChart>& charts, int columns, const std::string& title,
                       const std::string& png_path) {
  columns = std::max(1, columns);
  const int n = static_cast<int>(charts.size());
  const int rows = std::max(1, (n + columns - 1) / columns);
  int cw = 240, ch = 180;
  for (const auto& c : charts) cw = std::max(cw, c.width), ch = std::max(ch, c.height);
  const int head = title.empty() ? 0 : 36;
  const int W = cw * std::min(columns, std::max(1, n)), H = head + ch * rows;
  SurfacePtr canvas = makeSurface(W, H);
  ContextPtr ctx(cairo_create(canvas.get()));
  cairo_t* cr = ctx.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  if (!title.empty()) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, title, W / 2.0, 10, 16, 0.5, 0.0, true);
  }
  for (int i = 0; i < n; ++i)
    drawLineChart(cr, charts[static_cast<std::size_t>(i)], (i % columns) * cw, head + (i / columns) * ch,
                  cw, ch);
  cairo_surface_flush(canvas.get());
  savePng(canvas.get(), png_path);
}

void tilePngs(const std::vector<std::vector<std::string>>& rows,
              const std::vector<std::string>& row_labels, const std::vector<std::string>& column_labels,
              const std::string& title, const std::string& png_path, int cell_width) {
  // Load every picture first to know the cell heights.
  std::vector<std::vector<SurfacePtr>> images(rows.size());
  std::size_t columns = column_labels.size();
  double cell_h = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    columns = std::max(columns, rows[r].size());
    for (const auto& path : rows[r]) {
      SurfacePtr s;
      std::error_code ec;
      if (fs::exists(path, ec)) {
        s.reset(cairo_image_surface_create_from_png(path.c_str()));
        if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS) s.reset();
      }
      if (s)
        cell_h = std::max(cell_h, cell_width * static_cast<double>(cairo_image_surface_get_height(s.get())) /
                                      std::max(1, cairo_image_surface_get_width(s.get())));
      images[r].push_back(std::move(s));
    }
  }
  if (cell_h <= 0) cell_h = cell_width;
  double label_w = 0;
  if (!row_labels.empty()) {
    // Wide enough for the longest label in the bold 14 px face used below.
    for (const auto& l : row_labels) label_w = std::max(label_w, textSize(l, 14, true).width + 20.0);
  }
  const double head = title.empty() ? 8 : 40,
               col_head = column_labels.empty() ? 0 : 26;
  const int W = static_cast<int>(label_w + cell_width * static_cast<double>(std::max<std::size_t>(1, columns)));
  const int H = static_cast<int>(head + col_head + cell_h * static_cast<double>(std::max<std::size_t>(1, rows.size())));
  SurfacePtr canvas = makeSurface(W, H);
  ContextPtr ctx(cairo_create(canvas.get()));
  cairo_t* cr = ctx.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  if (!title.empty()) text(cr, title, W / 2.0, 10, 17, 0.5, 0.0, true);
  for (std::size_t c = 0; c < column_labels.size(); ++c)
    text(cr, column_labels[c], label_w + cell_width * (static_cast<double>(c) + 0.5), head + 4, 14, 0.5, 0.0, true);
  for (std::size_t r = 0; r < images.size(); ++r) {
    const double y0 = head + col_head + cell_h * static_cast<double>(r);
    if (r < row_labels.size()) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      text(cr, row_labels[r], label_w - 8, y0 + cell_h / 2, 14, 1.0, 0.5, true);
    }
    for (std::size_t c = 0; c < images[r].size(); ++c) {
      if (!images[r][c]) continue;
      cairo_surface_t* s = images[r][c].get();
      const double scale = cell_width / static_cast<double>(std::max(1, cairo_image_surface_get_width(s)));
      cairo_save(cr);
      cairo_translate(cr, label_w + cell_width * static_cast<double>(c), y0);
      cairo_scale(cr, scale, scale);
      cairo_set_source_surface(cr, s, 0, 0);
      cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_GOOD);
      cairo_paint(cr);
      cairo_restore(cr);
    }
  }
  cairo_surface_flush(canvas.get());
  savePng(canvas.get(), png_path);
}

}  // namespace poiplan::render
