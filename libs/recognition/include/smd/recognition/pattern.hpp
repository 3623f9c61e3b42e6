#pragma once
// Token regular expressions (thesis §4.2.3–4.2.4, DESIGN §6.4 engine; syntax:
// docs/formats.md#action-library--smd-library1-libraryjson): an action's pattern compiled to a minimal complete DFA
// over the 53-token alphabet, and the automata operations the Matcher and the overlap checks need
// (complement, product, emptiness with a shortest witness).
//
// Syntax: tokens (whitespace optional, "T_YT_Z" reads as T_Y T_Z), juxtaposition, `|` (also written
// `\|`, as in the thesis's tables), postfix `*`, `+`, `?`, parentheses. Stacked postfix operators
// combine (`T_Z*+` is `T_Z*`). Empty patterns, empty alternatives ("(|T_Z)", "T_Z|") and empty
// groups "()" are errors: use `?` for an optional part.

#include <smd/recognition/token.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace smd::recognition {

// Bounds on the work a user-written pattern may cause. Exceeding one throws smd::Error.
struct PatternLimits {
    std::size_t max_dfa_states = 4096; // subset construction, counting the dead state
    std::size_t max_nesting = 200;     // depth of parentheses
};

// Default bound on the states of a product automaton (intersect, unite).
inline constexpr std::size_t kDefaultMaxProductStates = std::size_t{1} << 16;

// An immutable complete DFA over the token alphabet. States are dense ids in [0, state_count());
// every state has a successor for each of the kTokenCount tokens.
class Dfa {
public:
    using State = std::uint32_t;

    // The empty language: one dead start state.
    Dfa();
    // From a row-major table (transitions[state * kTokenCount + token]) and accepting flags. Throws
    // std::invalid_argument when the sizes disagree or a target or the start is out of range.
    static Dfa from_table(std::vector<State> transitions, std::vector<bool> accepting, State start);

    std::size_t state_count() const noexcept { return m_accepting.size(); }
    State start() const noexcept { return m_start; }
    // The hot path of the Matcher: one flat table lookup, no checks.
    State next(State state, Token token) const noexcept {
        return m_next[static_cast<std::size_t>(state) * kTokenCount + token];
    }
    bool accepting(State state) const noexcept { return m_accepting[state] != 0; }
    // Some word leads from `state` to acceptance (an accepting state is live). A streaming matcher
    // stops extending a match once its state is not live.
    bool live(State state) const noexcept { return m_live[state] != 0; }
    // No word is accepted from `state` any more (!live). A minimized DFA has at most one such state.
    bool is_dead(State state) const noexcept { return m_live[state] == 0; }

    // Same states, accepting flags flipped: the words over the alphabet this DFA rejects.
    Dfa complement() const;
    // Product automata (reachable pairs only). Throw smd::Error past max_states states.
    Dfa intersect(const Dfa& other, std::size_t max_states = kDefaultMaxProductStates) const;
    Dfa unite(const Dfa& other, std::size_t max_states = kDefaultMaxProductStates) const;
    // The minimal DFA of the same language (Hopcroft), states numbered in breadth-first order from the
    // start (start = 0, tokens in id order), so equal languages give identical tables.
    Dfa minimized() const;

    bool empty() const noexcept { return !live(m_start); }
    // A shortest accepted word, the lexicographically smallest by token id among those; nullopt when
    // the language is empty.
    std::optional<std::vector<Token>> shortest_word() const;
    // L(this) ⊆ L(other) / L(this) = L(other).
    bool subset_of(const Dfa& other) const;
    bool equivalent(const Dfa& other) const;

    // The whole sequence is a word of the language.
    bool matches(std::span<const Token> tokens) const noexcept;
    // Length of the longest prefix of `tokens` in the language (0 when only the empty word is);
    // nullopt when no prefix is. Stops reading at the first non-live state.
    std::optional<std::size_t> longest_prefix_match(std::span<const Token> tokens) const noexcept;

    // Identical tables, flags and start (not language equality; see equivalent()).
    friend bool operator==(const Dfa&, const Dfa&) = default;

private:
    Dfa(std::vector<State> transitions, std::vector<std::uint8_t> accepting, State start);

    std::vector<State> m_next;             // state * kTokenCount + token
    std::vector<std::uint8_t> m_accepting; // 0 / 1 per state
    std::vector<std::uint8_t> m_live;      // 0 / 1 per state, derived at construction
    State m_start = 0;
};

// An action's compiled pattern: its text, the canonical form of the simplified expression and the
// minimal DFA of its language.
class Pattern {
public:
    // Parses, simplifies and compiles. Throws smd::Error located at the action ("action 'Walk'") with
    // the 1-based column of the problem in the pattern, or when a limit is exceeded.
    static Pattern compile(std::string_view text, std::string_view action_name, const PatternLimits& limits = {});

    const std::string& text() const noexcept { return m_text; }
    const std::string& action() const noexcept { return m_action; }
    // Minimal, complete.
    const Dfa& dfa() const noexcept { return m_dfa; }
    // The simplified expression re-printed ("(T_Z T_X_Z T_N_X_Z)+", tokens separated by one space,
    // `|` unspaced, parentheses only where needed); compiling it gives the same language.
    const std::string& to_string() const noexcept { return m_canonical; }

    bool matches(std::span<const Token> tokens) const noexcept { return m_dfa.matches(tokens); }

private:
    Pattern() = default;

    std::string m_text;
    std::string m_action;
    std::string m_canonical;
    Dfa m_dfa;
};

// Reads a token string such as "T_Z T_X_Z" or "T_ZT_X_Z" (whitespace optional). Throws smd::Error
// with the 1-based column of an unknown name or stray character.
std::vector<Token> parse_tokens(std::string_view text);
// Token names joined by single spaces ("" for no tokens).
std::string format_tokens(std::span<const Token> tokens);

} // namespace smd::recognition
