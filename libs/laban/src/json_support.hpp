#pragma once
// Helpers shared by libs/laban's sources: JSON parsing with the error located by line and column,
// located errors, and numbers written in full for messages. Private.
#include <smd/error.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace smd::laban::detail {

// A Location of `where` in `source`.
Location at(const std::string& source, const std::string& where);
// Parses `text`; a syntax error throws smd::Error with the line and column in `source`.
nlohmann::json parse_json(std::string_view text, const std::string& source);
// Throws smd::Error at `where` (no file).
[[noreturn]] void fail(const std::string& where, const std::string& message);
// v with 17 significant digits.
std::string num(double v);

} // namespace smd::laban::detail
