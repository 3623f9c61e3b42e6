#pragma once
// What smd-view embeds into every page it writes, compiled into the tool by tools/smd-view/embed.cmake
// (see assets.cmake): three.js's UMD build with its non-module GLTFLoader and OrbitControls, and the
// page's own template, script and style from this folder.

#include <string_view>

namespace smd::view::assets {

extern const std::string_view three_version;     // "0.147.0"
extern const std::string_view three_js;          // three/build/three.min.js
extern const std::string_view gltf_loader_js;    // three/examples/js/loaders/GLTFLoader.js
extern const std::string_view orbit_controls_js; // three/examples/js/controls/OrbitControls.js
extern const std::string_view page_html;         // page.html: the template, with @SMD_...@ slots
extern const std::string_view viewer_js;         // viewer.js: the scene, timeline, doodle
extern const std::string_view viewer_css;        // viewer.css

} // namespace smd::view::assets
