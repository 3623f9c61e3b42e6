#pragma once
// JSON helpers shared by the readers of libs/laban (hmm_io, the classifiers' JSON forms, model files):
// parsing with the error located by line and column, and located member access. Private.
#include <smd/error.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace smd::laban::detail {

// A Location of `where` in `source`.
Location at(const std::string& source, const std::string& where);
// Parses `text`; a syntax error throws smd::Error with the line and column in `source`.
nlohmann::json parse_json(std::string_view text, const std::string& source);

} // namespace smd::laban::detail
