// The files of report.html's viewer, inlined into the library at build time by
// io/viewer/viewer_assets.cmake: three.js (npm package `three`, see
// scripts/install-viewer-deps.sh) and io/viewer/viewer.js, .css and report_template.html.
#pragma once

#include <string_view>
#include <vector>

namespace hexweb::io::viewer {

struct Asset {
  const char* name;       // "three", "OrbitControls.js", ..., "viewer.js"
  std::string_view text;  // the file, or its gzip stream when `gzip`
  bool gzip = false;
};

// ES modules in dependency order; the last one is the viewer.
const std::vector<Asset>& modules();
// The page with placeholders @HEXWEB_TITLE@, @HEXWEB_STYLE@, @HEXWEB_MODULES@, @HEXWEB_DATA@.
std::string_view reportTemplate();
std::string_view style();

}  // namespace hexweb::io::viewer
