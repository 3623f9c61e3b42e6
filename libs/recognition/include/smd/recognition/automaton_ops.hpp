#pragma once
// Operations on token automata beyond the Dfa class (pattern.hpp): §4.5's loop closure, the
// proper-prefix and non-empty-word languages the overlap checks (overlap.hpp) compare, and the
// reversion of a DFA to a token regular expression by state elimination (§4.2.4).

#include <smd/recognition/pattern.hpp>

#include <cstddef>
#include <optional>
#include <string>

namespace smd::recognition {

// §4.5: the words v·u for which u·v is a word of `dfa` (every cyclic shift; contains L(dfa)), as a
// minimal DFA. Throws smd::Error when the subset construction needs more than max_states states.
Dfa loop_closure(const Dfa& dfa, std::size_t max_states = 4096);

// The words u for which u·v is accepted for some non-empty v (every state with a live successor
// accepts), minimal.
Dfa proper_prefixes(const Dfa& dfa);

// The non-empty words of `dfa` (L ∖ {ε}), minimal.
Dfa without_empty_word(const Dfa& dfa);

inline constexpr std::size_t kDefaultMaxRegexLength = 2000;

// A regular expression for L(dfa) by state elimination (states of fewest in × out edges first), with
// light simplification (ε, ∅, x x* = x+, (x)? and unneeded parentheses). The result is accepted by
// Pattern::compile and denotes the same language, except for the two languages the pattern syntax
// cannot write: ∅ gives "" and {ε} gives "ε". nullopt when an intermediate expression grows past
// max_length characters.
std::optional<std::string> to_regex(const Dfa& dfa, std::size_t max_length = kDefaultMaxRegexLength);

} // namespace smd::recognition
