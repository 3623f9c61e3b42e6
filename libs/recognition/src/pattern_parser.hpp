#pragma once
// Private: the recursive-descent parser of the pattern syntax
// (docs/formats.md#action-library--smd-library1-libraryjson), and the token reader it shares with parse_tokens().

#include "ast.hpp"

#include <cstddef>
#include <string_view>

namespace smd::recognition::detail {

// Parses `text` into an unsimplified tree. Errors throw smd::Error with where = "action '<name>'",
// column = 1-based column of the problem, and a message saying what was expected. Parentheses nested
// deeper than max_nesting are an error, so recursion is bounded.
Node parse_pattern(std::string_view text, std::string_view action_name, std::size_t max_nesting);

} // namespace smd::recognition::detail
