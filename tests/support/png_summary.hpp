// What a PNG holds, for the tests of pictures: its size and how varied its pixels are.
#pragma once

#include <cairo.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace poiplan::test {

struct PngSummary {
  int width = 0, height = 0;
  std::size_t distinct_colours = 0;  ///< counted up to 65536
};

/// @throw std::runtime_error when the file is missing or not a PNG.
inline PngSummary summarizePng(const std::string& png_path) {
  const auto destroy = [](cairo_surface_t* s) { cairo_surface_destroy(s); };
  std::unique_ptr<cairo_surface_t, decltype(destroy)> s(
      cairo_image_surface_create_from_png(png_path.c_str()), destroy);
  const cairo_status_t status = cairo_surface_status(s.get());
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cannot read picture '" + png_path + "': " +
                             cairo_status_to_string(status));
  PngSummary r;
  r.width = cairo_image_surface_get_width(s.get());
  r.height = cairo_image_surface_get_height(s.get());
  const unsigned char* data = cairo_image_surface_get_data(s.get());
  const int stride = cairo_image_surface_get_stride(s.get());
  std::unordered_set<std::uint32_t> colours;
  for (int j = 0; j < r.height && colours.size() < 65536; ++j)
    for (int i = 0; i < r.width && colours.size() < 65536; ++i)
      colours.insert(reinterpret_cast<const std::uint32_t*>(data + j * stride)[i]);
  r.distinct_colours = colours.size();
  return r;
}

}  // namespace poiplan::test
