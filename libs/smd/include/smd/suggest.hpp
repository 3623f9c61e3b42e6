#pragma once
// "Did you mean" for names a user typed: the known names nearest a misspelt one, by the edit
// distance people make when they type (a letter wrong, missing, added, or two swapped), ignoring
// case. Messages that reject a name (an action, a track, an animation, a model) list the known ones
// and add the near misses (docs/tools.md#messages).

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace smd {

// The optimal-string-alignment (restricted Damerau–Levenshtein) distance between `a` and `b`,
// ASCII letters compared case-insensitively: substitutions, insertions, deletions and swaps of two
// adjacent characters each cost 1 ("Wlak" → "Walk" is 1, "walk" → "Walk" is 0).
std::size_t edit_distance(std::string_view a, std::string_view b);

// The names of `known` close enough to `wanted` to be what was meant, nearest first (ties in the
// order of `known`), at most `max_count`: a distance of at most max(1, |wanted| / 3) — one slip in
// a short name, two in a name of six letters. A name equal to `wanted` is never suggested.
std::vector<std::string> nearest_names(std::string_view wanted, std::span<const std::string> known,
                                       std::size_t max_count = 3);

// "did you mean 'Walk'?" or "did you mean 'Walk' or 'Walk Back'?"; "" when no name is near.
std::string did_you_mean(std::string_view wanted, std::span<const std::string> known);

// "'Idle', 'Walk', 'Jump'" (quoted, comma-separated); at most `max_count` names, then "and N more".
std::string quoted_list(std::span<const std::string> names, std::size_t max_count = 40);

} // namespace smd
