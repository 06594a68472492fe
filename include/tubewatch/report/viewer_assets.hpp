#pragma once
// The browser code bundled into the report at build time (cmake/Viewer.cmake):
// three.js as pinned by web/package-lock.json (from the npm registry) and
// tubewatch's own viewer, web/viewer.js. When the build could not install three.js
// (no npm, no registry), viewer_bundled() is false, both texts are empty and the
// report keeps its SVG figures only (CMake said so in one line).
#include <string_view>

namespace tubewatch {

/// True when the build bundled the 3-D viewer.
bool viewer_bundled() noexcept;
/// three.module.min.js, verbatim (an ES module; empty when not bundled).
std::string_view viewer_three_js() noexcept;
/// web/viewer.js, verbatim (an ES module; empty when not bundled).
std::string_view viewer_app_js() noexcept;
/// The pinned three.js version ("0.170.0"; empty when not bundled).
std::string_view viewer_three_version() noexcept;

}  // namespace tubewatch
