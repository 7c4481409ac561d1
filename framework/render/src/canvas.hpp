// The cairo toolkit every picture of poiplan is drawn with (top views, bar and line charts,
// tiles): surfaces, PNG output, text and axis ticks. Internal to libpoiplan_render.
#pragma once

#include <cairo.h>

#include <memory>
#include <string>
#include <vector>

#include "poiplan/render/render.hpp"

namespace poiplan::render::canvas {

inline constexpr const char* kFont = "DejaVu Sans";

/// Own a cairo surface or context.
struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

/// An ARGB32 image of w x h pixels (at least 1 x 1). @throw std::runtime_error.
SurfacePtr makeSurface(int w, int h);
/// Encodes `surface` as PNG and writes it to `path` atomically. @throw FileError.
void savePng(cairo_surface_t* surface, const std::string& path);

void setColour(cairo_t* cr, const Rgb& c, double alpha = 1.0);

struct TextSize {
  double width, height;
};
/// Draws `s` with its ink box aligned at (x, y): align 0 = left/top, 0.5 centre, 1 right/bottom;
/// `vertical` turns it a quarter left (a y-axis label).
TextSize text(cairo_t* cr, const std::string& s, double x, double y, double size, double align_x,
              double align_y, bool bold = false, bool vertical = false);

/// The ink size `s` would have in the face text() draws it with.
TextSize textSize(const std::string& s, double size, bool bold = false);

/// A "nice" tick step (1, 2 or 5 times a power of ten) giving at most about `max_ticks` ticks
/// over `range`.
double niceStep(double range, double max_ticks);
/// The multiples of niceStep(hi - lo, max_ticks) within [lo, hi]; {lo} for an empty range.
std::vector<double> niceTicks(double lo, double hi, double max_ticks);
/// A tick's label: rounded to the step (no "-0", no 0.30000000000000004), in exponent form
/// beyond 1e4 or below 1e-3.
std::string tickLabel(double v, double step);

}  // namespace poiplan::render::canvas
