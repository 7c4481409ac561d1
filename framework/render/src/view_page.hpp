// The browser views' template (view_page.cpp): the HTML shell and the pages' scripts, as
// C++ raw strings so that the page needs no file at run time besides three.js.
#pragma once

namespace poiplan::render::view_page {

/// The HTML shell with @TITLE@ and @BODY@ (the data, the libraries and the scripts) to fill.
extern const char* const kShell;
/// Shared by every page: error capture, data decoding, colour ramps, the 3-D viewer
/// (camera, orbit controls, grid, axes, scale), the legend and the panel.
extern const char* const kCommon;
/// Each page's own script; reads DATA and sets window.poiplanReady when drawn.
extern const char* const kPlan;
extern const char* const kFlight;
extern const char* const kBench;

}  // namespace poiplan::render::view_page
