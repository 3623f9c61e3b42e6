#pragma once
// Overlap checks between action patterns (thesis §4.2.4) and looping actions (§4.5).
//
// §4.2.4 checks two token regular expressions for a common word: Thompson NFA → DFA (Pattern::compile),
// complement, product, emptiness, and turns the intersection back into a regular expression (the
// thesis's example: T_Z* T_Y+ T_X* ∩ T_Z* T_Y+ = T_Z* T_Y+). Besides common words, a word of one
// action that is a proper prefix of a word of another decides longest-match outcomes in a stream, so
// it is reported too. Only non-empty words count: the Matcher never reports an empty match. The
// automaton operations these checks are made of (loop_closure, proper_prefixes, without_empty_word,
// to_regex) are in automaton_ops.hpp.

#include <smd/library.hpp>
#include <smd/recognition/automaton_ops.hpp>
#include <smd/recognition/pattern.hpp>
#include <smd/recognition/token.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace smd::recognition {

struct Finding {
    enum class Kind {
        intersect, // a non-empty word accepted by both a and b, neither language inside the other
        subset,    // L(a) ⊂ L(b) (proper; non-empty words)
        equal,     // L(a) = L(b) (non-empty words)
        prefix     // a non-empty word of a is a proper prefix of a word of b (longest match picks b)
    };
    Kind kind = Kind::intersect;
    std::string a, b;             // action names, or "Interaction/role k" (k 0-based, as in constraints)
    std::vector<Token> witness;   // a shortest such word (smallest by token id among those)
    std::vector<Token> continuation; // Prefix only: a shortest non-empty v with witness·v in L(b)
    // Intersect/Subset/Equal: L(a) ∩ L(b); Prefix: the words of a that are proper prefixes of words of
    // b. "" when too long (regex_too_long).
    std::string intersection_regex;
    bool regex_too_long = false;
};

const char* to_string(Finding::Kind kind) noexcept; // "intersect", "subset", "equal", "prefix"

struct OverlapOptions {
    PatternLimits pattern;                          // compiling each pattern
    std::size_t max_product_states = kDefaultMaxProductStates;
    std::size_t max_loop_states = 4096;             // loop_closure of "loop": true actions
    std::size_t max_regex_length = kDefaultMaxRegexLength;
    bool prefixes = true;                           // report Prefix findings
    // Include interaction roles. A role is not compared with the action it performs (RoleSpec.action)
    // nor with the other roles of its interaction: those overlaps are by design.
    bool roles = true;
};

// Every pair of actions (and interaction roles): one symmetric finding (Intersect, Subset or Equal)
// per unordered pair whose languages share a non-empty word, and one Prefix finding per ordered pair
// (a, b) where one exists. In library order (pairs i < j; the prefix findings of (i, j) then (j, i)
// after the pair's symmetric one). Actions with "loop": true are checked through loop_closure. Throws
// smd::Error when a pattern does not compile or a limit is exceeded.
std::vector<Finding> check_library(const Library& library, const OverlapOptions& options = {});

// Actions that can never win a match on their own (a doodle of it followed by a pause): every
// non-empty word they accept is accepted by an action earlier in library order, which exact ties go
// to. For each such action (in library order), its name and the earlier actions covering it. Loop
// actions count through their closure.
struct Shadowed {
    std::string action;
    std::vector<std::string> by;
};
std::vector<Shadowed> shadowed_actions(const Library& library, const OverlapOptions& options = {});

// Human-readable report, one block per finding ("No overlaps." when none).
std::string format_report(const std::vector<Finding>& findings);
// {"clean": bool, "findings": [{"kind", "a", "b", "witness": [names], "continuation": [names]
// (prefix), "intersection": string or null when too long}]}, with a final newline.
std::string format_report_json(const std::vector<Finding>& findings);

} // namespace smd::recognition
