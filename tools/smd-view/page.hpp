#pragma once
// What smd-view puts in its page: the data the viewer script reads, and the page itself.

#include <smd/action_list.hpp>
#include <smd/take.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace smd::view {

using nlohmann::json;

// The glb's glTF JSON: its container checked by the glTF reader's own check, its JSON chunk read by
// the reading layer (bounded nesting, located errors).
json glb_json(std::string_view bytes, const std::string& file);

// {"title", "animation", "animation_index", "segments"}: the animation played (`wanted`, else
// "scene", else the first; an unknown `wanted` is an error listing the file's) and its
// extras.segments. `file` names the glb in errors.
json animation_data(const json& document, const std::string& wanted, const std::string& file, const std::string& title);

// The take's positions (0.1 mm) and times (0.1 ms) per track.
json take_data(const smd::Take& take, const std::string& file);

// The action list's segments per track; checked against `take` (validate_actions) when given.
json actions_data(const smd::ActionList& list, const std::string& file, const smd::Take* take,
                  const std::string& take_file);

// The self-contained HTML page: the embedded template filled with the data, three.js, the viewer
// script and the glb as base64. Every "<" of the data is written \u003c.
std::string page_html(const json& data, const std::string& title, std::string_view glb_bytes);

// Past 20 MB: browsers may be slow to open it.
bool large_page(const std::string& page);

} // namespace smd::view
