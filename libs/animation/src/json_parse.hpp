#pragma once
// JSON parsing for the animation layer's own formats (rig, keyframes, stages, partition): a syntax
// error becomes an smd::Error at the line and column of the source text.

#include <smd/error.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace smd::animation::detail {

// The line and column of nlohmann's 1-based byte offset `byte` in `text`.
Location json_location(std::string_view text, const std::string& source, std::size_t byte);

// Parses `text`; throws smd::Error{source, line, column} "invalid JSON: …" on a syntax error.
nlohmann::json parse_json(std::string_view text, const std::string& source);

} // namespace smd::animation::detail
