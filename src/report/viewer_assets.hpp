#pragma once
// The report viewer's script and style (viewer/ bundled by esbuild at build time), compiled into
// the library by cmake/sphereguard_viewer.cmake. Both are plain ASCII.
#include <string>

namespace sphereguard::internal {

/// The minified viewer bundle (three.js and viewer/src), an IIFE that reads the page's data.
std::string viewer_script();

/// The viewer's style sheet.
std::string viewer_style();

}  // namespace sphereguard::internal
