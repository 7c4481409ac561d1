#include "canvas.hpp"

#include <dlfcn.h>
#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include "poiplan/error.hpp"
#include "poiplan/io/trajectory_io.hpp"

namespace poiplan::render::canvas {

namespace {

#if defined(__SANITIZE_ADDRESS__)
// cairo's toy font faces and fontconfig's configuration are process-wide caches that live
// until exit by design, which LeakSanitizer reports as leaks. In sanitizer builds only, free
// them at exit (FcFini looked up at run time: libfontconfig is loaded by cairo, poiplan does
// not link it itself).
void releaseFontCachesAtExit() {
  static std::once_flag once;
  std::call_once(once, [] {
    std::atexit([] {
      cairo_debug_reset_static_data();
      if (void* fini = dlsym(RTLD_DEFAULT, "FcFini")) reinterpret_cast<void (*)()>(fini)();
    });
  });
}
#else
void releaseFontCachesAtExit() {}
#endif

}  // namespace

SurfacePtr makeSurface(int w, int h) {
  SurfacePtr s(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, std::max(1, w), std::max(1, h)));
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string("cairo: cannot create a ") + std::to_string(w) + "x" +
                             std::to_string(h) + " image: " +
                             cairo_status_to_string(cairo_surface_status(s.get())));
  return s;
}

void savePng(cairo_surface_t* surface, const std::string& path) {
  std::string bytes;
  const auto write = [](void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
  };
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface, write, &bytes);
  if (status != CAIRO_STATUS_SUCCESS)
    throw FileError("cannot encode picture '" + path + "': " + cairo_status_to_string(status));
  io::writeFileAtomically(path, bytes);
}

void setColour(cairo_t* cr, const Rgb& c, double alpha) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

TextSize text(cairo_t* cr, const std::string& s, double x, double y, double size, double align_x,
              double align_y, bool bold, bool vertical) {
  releaseFontCachesAtExit();
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  if (vertical) cairo_rotate(cr, -M_PI / 2.0);
  cairo_move_to(cr, -e.x_bearing - align_x * e.width, -e.y_bearing - align_y * e.height);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
  return {e.width, e.height};
}

TextSize textSize(const std::string& s, double size, bool bold) {
  releaseFontCachesAtExit();
  const SurfacePtr probe = makeSurface(1, 1);
  const ContextPtr cr(cairo_create(probe.get()));
  cairo_select_font_face(cr.get(), kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr.get(), size);
  cairo_text_extents_t e;
  cairo_text_extents(cr.get(), s.c_str(), &e);
  return {e.width, e.height};
}

double niceStep(double range, double max_ticks) {
  const double raw = range / std::max(1.0, max_ticks);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  return (norm <= 1.0 ? 1.0 : norm <= 2.0 ? 2.0 : norm <= 5.0 ? 5.0 : 10.0) * mag;
}

std::vector<double> niceTicks(double lo, double hi, double max_ticks) {
  const double range = hi - lo;
  if (!(range > 0)) return {lo};
  const double step = niceStep(range, max_ticks);
  std::vector<double> out;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step)
    out.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return out;
}

std::string tickLabel(double v, double step) {
  if (std::fabs(v) < step * 1e-6) v = 0.0;  // no "-0"
  const double a = std::fabs(v);
  if (a >= 1e4 || (a < 1e-3 && v != 0.0)) return fmt::format("{:.0e}", v);
  return fmt::format("{:g}", std::round(v / step * 1e6) / 1e6 * step);
}

}  // namespace poiplan::render::canvas
